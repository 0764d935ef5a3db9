package gaitlearning.fmi4j;

import java.io.File;
import java.util.ArrayList;
import java.util.List;

import no.ntnu.ihb.fmi4j.Fmi4jVariableUtils;
import no.ntnu.ihb.fmi4j.IntegerRead;
import no.ntnu.ihb.fmi4j.importer.fmi2.CoSimulationFmu;
import no.ntnu.ihb.fmi4j.importer.fmi2.CoSimulationSlave;
import no.ntnu.ihb.fmi4j.importer.fmi2.Fmu;

/**
 * N instances of one controller FMU wired in a ring, as another tool's
 * user would wire them: connector 0 of module i (msg_out[1], msg_in[1]) is
 * cabled to connector 1 of module i+1 (msg_in[2], msg_out[2]).  Only
 * module 0 gets the scripted reward, at the end of every iteration; the
 * others learn each boundary from the SYNC words that cross the wires.
 *
 * Usage: java -cp fmi4j-harness.jar gaitlearning.fmi4j.Ring FMU N PERIOD ITERATIONS
 *
 * Prints one JSON line per module; exit 0, or 2 when an FMI call was not
 * OK (message on stderr), 64 on bad usage.
 */
public final class Ring {
    private static final class Failure extends RuntimeException {
        private static final long serialVersionUID = 1L;

        Failure(String message) {
            super(message);
        }
    }

    private static void ok(boolean success, String what) {
        if (!success) throw new Failure(what);
    }

    private static int readInt(CoSimulationSlave s, String var) {
        IntegerRead r = Fmi4jVariableUtils.readInteger(s, var);
        ok(r.getStatus() == no.ntnu.ihb.fmi4j.FmiStatus.OK, "getInteger(" + var + ") on " + s.getInstanceName());
        return r.getValue();
    }

    private static void writeInt(CoSimulationSlave s, String var, int v) {
        ok(Fmi4jVariableUtils.writeInteger(s, var, v) == no.ntnu.ihb.fmi4j.FmiStatus.OK,
                "setInteger(" + var + ") on " + s.getInstanceName());
    }

    public static void main(String[] args) throws Exception {
        if (args.length != 4) {
            System.err.println("usage: Ring FMU N PERIOD ITERATIONS");
            System.exit(64);
        }
        File file = new File(args[0]);
        int n = Integer.parseInt(args[1]);
        double period = Double.parseDouble(args[2]);
        int iterations = Integer.parseInt(args[3]);
        try (Fmu fmu = Fmu.from(file)) {
            CoSimulationFmu cs = fmu.asCoSimulationFmu();
            double h = cs.getModelDescription().getDefaultExperiment().getStepSize();
            int perIteration = (int) Math.round(period / h);
            List<CoSimulationSlave> m = new ArrayList<>();
            for (int i = 0; i < n; i++) {
                CoSimulationSlave s = cs.newInstance("m" + (i + 1));
                ok(s.setupExperiment(0.0, 0.0, 0.0), "setupExperiment");
                writeInt(s, "module_id", i);
                writeInt(s, "seed", 7);
                writeInt(s, "connectors", 2);
                ok(Fmi4jVariableUtils.writeReal(s, "period", period) == no.ntnu.ihb.fmi4j.FmiStatus.OK,
                        "setReal(period)");
                ok(s.enterInitializationMode(), "enterInitializationMode");
                ok(s.exitInitializationMode(), "exitInitializationMode");
                m.add(s);
            }
            int[][] out = new int[n][2];
            int[] syncsIn = new int[n];
            // The last reward reaches the farthest module n / 2 steps after module 0.
            int steps = iterations * perIteration + 1 + n / 2;
            int[] last = new int[n];
            // reached[i][j]: the step after which module i first counted iteration j.
            int[][] reached = new int[n][iterations + 2];
            for (int k = 0; k < steps; k++) {
                // Inputs of this step: what the neighbours sent in the last one.
                for (int i = 0; i < n; i++) {
                    int next = (i + 1) % n, prev = (i + n - 1) % n;
                    int in1 = out[next][1], in2 = out[prev][0];
                    syncsIn[i] += ((in1 >>> 24) == 1 ? 1 : 0) + ((in2 >>> 24) == 1 ? 1 : 0);
                    writeInt(m.get(i), "msg_in[1]", in1);
                    writeInt(m.get(i), "msg_in[2]", in2);
                }
                if (k > 0 && k % perIteration == 0) {
                    CoSimulationSlave s = m.get(0);
                    ok(Fmi4jVariableUtils.writeReal(s, "reward", 0.01 * (k / perIteration))
                            == no.ntnu.ihb.fmi4j.FmiStatus.OK, "setReal(reward)");
                    writeInt(s, "reward_count", k / perIteration);
                }
                for (int i = 0; i < n; i++) {
                    CoSimulationSlave s = m.get(i);
                    ok(s.doStep(k * h, h), "doStep(t=" + k * h + ") on m" + (i + 1) + ": " + s.getLastStatus());
                    out[i][0] = readInt(s, "msg_out[1]");
                    out[i][1] = readInt(s, "msg_out[2]");
                    int it = readInt(s, "iteration");
                    for (int j = last[i] + 1; j <= it && j < reached[i].length; j++) reached[i][j] = k;
                    last[i] = it;
                }
            }
            for (int i = 0; i < n; i++) {
                // How many steps this module trailed module 0 at a boundary.
                int maxLag = 0;
                for (int j = 1; j <= Math.min(last[i], last[0]) && j < reached[i].length; j++)
                    maxLag = Math.max(maxLag, reached[i][j] - reached[0][j]);
                System.out.println("{\"instance\":\"m" + (i + 1) + "\",\"steps\":" + steps
                        + ",\"iteration\":" + last[i] + ",\"syncs_in\":" + syncsIn[i]
                        + ",\"max_lag_steps\":" + maxLag + "}");
                ok(m.get(i).terminate(), "terminate");
            }
        } catch (Failure f) {
            System.out.flush();
            System.err.println("fmi4j ring: " + file.getName() + ": " + f.getMessage());
            System.exit(2);
        }
    }
}
