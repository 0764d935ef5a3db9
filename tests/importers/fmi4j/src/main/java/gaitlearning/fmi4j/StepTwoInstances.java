package gaitlearning.fmi4j;

import java.io.File;
import java.io.IOException;
import java.nio.charset.StandardCharsets;
import java.security.MessageDigest;
import java.security.NoSuchAlgorithmException;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.HexFormat;
import java.util.LinkedHashMap;
import java.util.List;
import java.util.Map;
import java.util.TreeSet;

import no.ntnu.ihb.fmi4j.Fmi4jVariableUtils;
import no.ntnu.ihb.fmi4j.FmiStatus;
import no.ntnu.ihb.fmi4j.IntegerRead;
import no.ntnu.ihb.fmi4j.RealRead;
import no.ntnu.ihb.fmi4j.importer.fmi2.CoSimulationFmu;
import no.ntnu.ihb.fmi4j.importer.fmi2.CoSimulationSlave;
import no.ntnu.ihb.fmi4j.importer.fmi2.Fmu;
import no.ntnu.ihb.fmi4j.modeldescription.DefaultExperiment;

/**
 * Loads one controller FMU with FMI4j, runs two co-simulation instances of it
 * side by side in this JVM and prints one JSON summary line per instance.
 *
 * Usage: java -jar fmi4j-harness.jar path/to/model.fmu
 *
 * Exit status: 0 all good; 2 an FMI call was not OK (message on stderr);
 * 3 the instances were not independent; 64 bad usage.
 */
public final class StepTwoInstances {
    private static final int STEPS = 200;
    private static final int REWARD_EVERY = 20;

    /** A failed check; main prints the message and exits with the code. */
    static final class Failure extends RuntimeException {
        private static final long serialVersionUID = 1L;
        final int exitCode;

        Failure(int exitCode, String message) {
            super(message);
            this.exitCode = exitCode;
        }
    }

    /** One FMU instance: its parameters, and what its outputs did. */
    static final class Module {
        final String name;
        final CoSimulationSlave slave;
        final int seed;
        final int moduleId;
        final List<String> intOutputs;
        final List<String> realOutputs;
        /** Distinct values of each output after the steps, for the summary. */
        final Map<String, TreeSet<Double>> seen = new LinkedHashMap<>();
        /** Snapshot after each step, to compare with a replay. */
        final List<String> trace = new ArrayList<>();
        int rewardsFed;
        double time;

        Module(CoSimulationFmu fmu, String name, int seed, int moduleId,
               List<String> intOutputs, List<String> realOutputs) {
            this.name = name;
            this.slave = fmu.newInstance(name);
            this.seed = seed;
            this.moduleId = moduleId;
            this.intOutputs = intOutputs;
            this.realOutputs = realOutputs;
            for (String v : intOutputs) seen.put(v, new TreeSet<>());
            for (String v : realOutputs) seen.put(v, new TreeSet<>());
        }

        void ok(boolean success, String call) {
            if (!success)
                throw new Failure(2, "FMI call " + call + " on instance '" + name
                        + "' returned " + slave.getLastStatus());
        }

        void ok(FmiStatus status, String call) {
            ok(status == FmiStatus.OK, call);
        }

        void initialise() {
            // No stop time: FMI4j 0.38's doStep refuses t + h > stopTime with no
            // tolerance, so rounding in the last t + h would fail the run.
            ok(slave.setupExperiment(0.0, 0.0, 0.0), "setupExperiment(start=0)");
            // Parameters are set by name: FMI4j looks the value reference up
            // in the modelDescription.xml it parsed.
            ok(Fmi4jVariableUtils.writeInteger(slave, "seed", seed), "setInteger(seed)");
            ok(Fmi4jVariableUtils.writeInteger(slave, "module_id", moduleId), "setInteger(module_id)");
            ok(slave.enterInitializationMode(), "enterInitializationMode");
            ok(slave.exitInitializationMode(), "exitInitializationMode");
        }

        void reward(int iteration, double value) {
            ok(Fmi4jVariableUtils.writeReal(slave, "reward", value), "setReal(reward)");
            ok(Fmi4jVariableUtils.writeInteger(slave, "reward_count", iteration + 1),
                    "setInteger(reward_count)");
            rewardsFed++;
        }

        int readInt(String var) {
            IntegerRead r = Fmi4jVariableUtils.readInteger(slave, var);
            ok(r.getStatus(), "getInteger(" + var + ")");
            return r.getValue();
        }

        double readReal(String var) {
            RealRead r = Fmi4jVariableUtils.readReal(slave, var);
            ok(r.getStatus(), "getReal(" + var + ")");
            return r.getValue();
        }

        /** Every output, integers first, each as a double (exact for Integer). */
        double[] outputs() {
            double[] v = new double[intOutputs.size() + realOutputs.size()];
            for (int i = 0; i < intOutputs.size(); i++) v[i] = readInt(intOutputs.get(i));
            for (int i = 0; i < realOutputs.size(); i++) v[intOutputs.size() + i] = readReal(realOutputs.get(i));
            return v;
        }

        String snapshot() {
            return Arrays.toString(outputs());
        }

        void step(int k, double h) {
            // FMI4j 0.38.0 cannot read the FMU's clock (its JNI library has no
            // fmi2GetRealStatus), but the FMU fails a doStep whose
            // currentCommunicationPoint is not its own time, so an OK here
            // proves this instance's clock stood at k * h (a product, not a
            // running sum, so no rounding drift).
            ok(slave.doStep(k * h, h), "doStep(t=" + k * h + ", h=" + h + ")");
            time = (k + 1) * h;
            double[] v = outputs();
            int i = 0;
            for (TreeSet<Double> values : seen.values()) values.add(v[i++]);
            trace.add(Arrays.toString(v));
        }

        void terminate() {
            ok(slave.terminate(), "terminate");
        }

        String summary(String fmuId, double h) {
            StringBuilder j = new StringBuilder("{");
            j.append("\"fmu\":").append(quote(fmuId));
            j.append(",\"instance\":").append(quote(name));
            j.append(",\"seed\":").append(seed);
            j.append(",\"module_id\":").append(moduleId);
            j.append(",\"steps\":").append(trace.size());
            j.append(",\"step_size\":").append(h);
            j.append(",\"final_time\":").append(time);
            j.append(",\"iteration\":").append(readInt("iteration"));
            j.append(",\"rewards_fed\":").append(rewardsFed);
            // Only printed when every independence check passed.
            j.append(",\"independent\":true");
            // Lets the caller see that the two seeds gave different runs.
            j.append(",\"trace_digest\":").append(quote(digest(String.join("\n", trace))));
            j.append(",\"outputs_seen\":{");
            String sep = "";
            for (Map.Entry<String, TreeSet<Double>> e : seen.entrySet()) {
                boolean integer = intOutputs.contains(e.getKey());
                j.append(sep).append(quote(e.getKey())).append(":[");
                String vsep = "";
                for (double v : e.getValue()) {
                    // NaN/Infinity print as such; Python's json reads them.
                    j.append(vsep).append(integer ? Long.toString((long) v) : Double.toString(v));
                    vsep = ",";
                }
                j.append(']');
                sep = ",";
            }
            return j.append("}}").toString();
        }
    }

    private static String digest(String s) {
        try {
            byte[] d = MessageDigest.getInstance("SHA-256").digest(s.getBytes(StandardCharsets.UTF_8));
            return HexFormat.of().formatHex(d, 0, 8);
        } catch (NoSuchAlgorithmException e) {
            throw new IllegalStateException(e); // every JVM has SHA-256
        }
    }

    private static String quote(String s) {
        return '"' + s.replace("\\", "\\\\").replace("\"", "\\\"") + '"';
    }

    /**
     * Steps all modules together for STEPS steps, feeding the same reward to
     * each every REWARD_EVERY steps.  Around each doStep it checks that no
     * other instance's outputs moved; a moved clock would fail that
     * instance's own next doStep.
     */
    private static void run(List<Module> modules, double h) {
        for (int k = 0; k < STEPS; k++) {
            if (k > 0 && k % REWARD_EVERY == 0) {
                int iteration = k / REWARD_EVERY - 1;
                for (Module m : modules) m.reward(iteration, 0.01 * (iteration + 1));
            }
            for (Module m : modules) {
                Map<Module, String> before = new LinkedHashMap<>();
                for (Module o : modules) if (o != m) before.put(o, o.snapshot());
                m.step(k, h);
                for (Map.Entry<Module, String> e : before.entrySet()) {
                    String after = e.getKey().snapshot();
                    if (!after.equals(e.getValue()))
                        throw new Failure(3, "doStep on instance '" + m.name + "' at step " + k
                                + " changed instance '" + e.getKey().name + "': "
                                + e.getValue() + " -> " + after);
                }
            }
        }
    }

    public static void main(String[] args) throws IOException {
        if (args.length != 1) {
            System.err.println("usage: java -jar fmi4j-harness.jar path/to/model.fmu");
            System.exit(64);
        }
        File file = new File(args[0]);
        String fmuId = file.getName().replaceFirst("\\.fmu$", "");
        try (Fmu fmu = Fmu.from(file)) {
            CoSimulationFmu cs = fmu.asCoSimulationFmu();
            DefaultExperiment de = cs.getModelDescription().getDefaultExperiment();
            if (de == null || !(de.getStepSize() > 0))
                throw new Failure(2, fmuId + ": FMI4j found no DefaultExperiment stepSize");
            double h = de.getStepSize();
            // atron_basic has a single actuator; the gait tables have arrays.
            boolean basic = cs.getModelDescription().getModelVariables().getByNameOrNull("action") != null;
            List<String> ints = basic ? List.of("iteration", "action") : List.of("iteration", "entry[1,1]");
            List<String> reals = basic ? List.of("command") : List.of("command[1]");

            Module a = new Module(cs, "a", 1, 0, ints, reals);
            Module b = new Module(cs, "b", 2, 1, ints, reals);
            a.initialise();
            b.initialise();
            run(List.of(a, b), h);

            // Replay each alone: if the instances shared any hidden state (a
            // static RNG or clock, say), the interleaved steps of the other one
            // would have changed its trajectory and the replay would differ.
            List<Module> all = new ArrayList<>(List.of(a, b));
            for (Module m : List.of(a, b)) {
                Module replay = new Module(cs, m.name + "_replay", m.seed, m.moduleId, ints, reals);
                all.add(replay);
                replay.initialise();
                run(List.of(replay), h);
                if (!replay.trace.equals(m.trace)) {
                    int k = 0;
                    while (replay.trace.get(k).equals(m.trace.get(k))) k++;
                    throw new Failure(3, "instance '" + m.name + "' run beside the other differs from a run"
                            + " alone at step " + k + ": " + m.trace.get(k) + " vs " + replay.trace.get(k));
                }
            }

            System.out.println(a.summary(fmuId, h));
            System.out.println(b.summary(fmuId, h));
            for (Module m : all) m.terminate();
        } catch (Failure f) {
            System.out.flush();
            System.err.println("fmi4j harness: " + fmuId + ": " + f.getMessage());
            System.exit(f.exitCode);
        }
    }
}
