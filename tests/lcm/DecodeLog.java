// Decodes every event of a run log with the generated Java types, finding
// each message's class by its fingerprint as lcm-spy does.  Prints one
// line per channel: channel, count, class.  Exits 1 on an unknown or
// undecodable message.
import java.io.DataInputStream;
import java.io.ByteArrayInputStream;
import java.io.IOException;
import java.util.Map;
import java.util.TreeMap;
import lcm.logging.Log;

public class DecodeLog {
    static final Class<?>[] TYPES = {
        gaitlearn.run_info_t.class, gaitlearn.event_t.class, gaitlearn.reward_t.class,
        gaitlearn.neighbour_msg_t.class, gaitlearn.module_input_t.class, gaitlearn.joints_t.class,
        gaitlearn.learner_state_t.class, gaitlearn.poses_t.class, gaitlearn.geometry_t.class,
        gaitlearn.log_check_t.class, gaitlearn.commands_t.class,
    };

    public static void main(String[] args) throws Exception {
        Map<Long, Class<?>> byFingerprint = new TreeMap<>();
        for (Class<?> c : TYPES)
            byFingerprint.put(c.getField("LCM_FINGERPRINT").getLong(null), c);
        Map<String, Integer> counts = new TreeMap<>();
        Map<String, String> names = new TreeMap<>();
        Log log = new Log(args[0], "r");
        while (true) {
            Log.Event ev;
            try {
                ev = log.readNext();
            } catch (IOException end) {
                break;
            }
            long fp = new DataInputStream(new ByteArrayInputStream(ev.data)).readLong();
            Class<?> c = byFingerprint.get(fp);
            if (c == null) {
                System.err.println("unknown fingerprint on " + ev.channel);
                System.exit(1);
            }
            c.getConstructor(byte[].class).newInstance((Object) ev.data);
            counts.merge(ev.channel, 1, Integer::sum);
            names.put(ev.channel, c.getSimpleName());
        }
        for (String ch : counts.keySet())
            System.out.println(ch + " " + counts.get(ch) + " " + names.get(ch));
    }
}
