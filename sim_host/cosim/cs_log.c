/* cs_log: framing and array-count checks of LCM run logs. */
#include "cosim/cs_log.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define LCM_MAGIC 0xEDA1DA01u
#define HEADER_BYTES 28 /* magic, event number, timestamp, channel and data lengths */

static uint64_t be(const uint8_t *p, int n)
{
    uint64_t v = 0;
    for (int i = 0; i < n; i++)
        v = v << 8 | p[i];
    return v;
}

static int check_channel(const char *path, long long num, long pos, const char *ch, int len,
                         sh_err *err)
{
    for (int i = 0; i < len; i++)
        if (!isgraph((unsigned char)ch[i]))
            return sh_err_set(err, path, 0, "event %lld at byte %ld: the channel name has a "
                              "non-printable byte: the log is corrupt " CS_LOG_FIX, num, pos);
    return 0;
}

/* One event header at `pos`; advances *pos past the event. */
static int check_event(FILE *f, const char *path, long size, long *pos, long long num,
                       int64_t *last_ts, sh_err *err)
{
    uint8_t h[HEADER_BYTES];
    char ch[CS_LOG_MAX_CHANNEL];
    if (size - *pos < HEADER_BYTES || fread(h, 1, HEADER_BYTES, f) != HEADER_BYTES)
        return sh_err_set(err, path, 0, "event %lld at byte %ld: the file ends inside the event "
                          "header: the log is truncated (fix: use a complete run.lcmlog)", num, *pos);
    if (be(h, 4) != LCM_MAGIC)
        return sh_err_set(err, path, 0, "byte %ld: no LCM event starts here (0x%08llx instead of "
                          "the magic 0x%08x): %s", *pos, (unsigned long long)be(h, 4), LCM_MAGIC,
                          num ? "the log is corrupt " CS_LOG_FIX : "not an LCM log (fix: give the run.lcmlog of a run)");
    long long eventnum = (long long)be(h + 4, 8);
    int64_t ts = (int64_t)be(h + 12, 8);
    int32_t chlen = (int32_t)be(h + 20, 4), dlen = (int32_t)be(h + 24, 4);
    if (eventnum != num)
        return sh_err_set(err, path, 0, "event %lld at byte %ld is numbered %lld: the log is "
                          "corrupt " CS_LOG_FIX, num, *pos, eventnum);
    if (ts < *last_ts)
        return sh_err_set(err, path, 0, "event %lld at byte %ld: timestamp %lld us is before the "
                          "previous event's %lld us: the log is corrupt " CS_LOG_FIX, num, *pos, (long long)ts,
                          (long long)*last_ts);
    if (chlen < 1 || chlen > CS_LOG_MAX_CHANNEL)
        return sh_err_set(err, path, 0, "event %lld at byte %ld: channel name length %d is not "
                          "in [1, %d]: the log is corrupt " CS_LOG_FIX, num, *pos, chlen, CS_LOG_MAX_CHANNEL);
    if (dlen < 0 || dlen > CS_LOG_MAX_DATA)
        return sh_err_set(err, path, 0, "event %lld at byte %ld: data length %d is not in "
                          "[0, %d]: the log is corrupt " CS_LOG_FIX, num, *pos, dlen, CS_LOG_MAX_DATA);
    long end = *pos + HEADER_BYTES + chlen + dlen;
    if (end > size)
        return sh_err_set(err, path, 0, "event %lld at byte %ld: its %d bytes of data run past the "
                          "end of the file (%ld bytes): the log is truncated (fix: use a complete "
                          "run.lcmlog)", num, *pos, dlen, size);
    if (fread(ch, 1, (size_t)chlen, f) != (size_t)chlen || fseek(f, end, SEEK_SET) != 0)
        return sh_err_set(err, path, 0, "event %lld at byte %ld cannot be read", num, *pos);
    if (check_channel(path, num, *pos, ch, chlen, err))
        return -1;
    *last_ts = ts;
    *pos = end;
    return 0;
}

/* A regular file, opened without blocking: a FIFO must not wait for a
 * writer, and a directory must be named as one. */
static FILE *open_log(const char *path, sh_err *err)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK);
    struct stat st;
    if (fd < 0 || fstat(fd, &st) != 0) {
        sh_err_set(err, path, 0, "cannot open the log: %s (fix: give the run.lcmlog of a run)",
                   strerror(errno));
        if (fd >= 0)
            close(fd);
        return NULL;
    }
    if (!S_ISREG(st.st_mode)) {
        sh_err_set(err, path, 0, "%s, not a log (fix: give the run.lcmlog of a run%s)",
                   S_ISDIR(st.st_mode) ? "is a directory" : "is not a regular file (a FIFO, device "
                   "or socket)", S_ISDIR(st.st_mode) ? ", e.g. DIR/run.lcmlog" : "");
        close(fd);
        return NULL;
    }
    FILE *f = fdopen(fd, "rb");
    if (!f) {
        sh_err_set(err, path, 0, "cannot open the log: %s (fix: give the run.lcmlog of a run)",
                   strerror(errno));
        close(fd);
    }
    return f;
}

int cs_log_check(const char *path, sh_err *err)
{
    FILE *f = open_log(path, err);
    if (!f)
        return -1;
    long size = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
    int rc = size < 0 || fseek(f, 0, SEEK_SET) != 0
                 ? sh_err_set(err, path, 0, "cannot read the log (fix: give a regular file)")
             : size == 0 ? sh_err_set(err, path, 0, "the log is empty (fix: give the run.lcmlog "
                                      "of a run)")
                         : 0;
    long pos = 0;
    int64_t last_ts = 0;
    for (long long num = 0; rc == 0 && pos < size; num++)
        rc = check_event(f, path, size, &pos, num, &last_ts, err);
    fclose(f);
    return rc;
}

/* ---- message layouts ---------------------------------------------------- */

/* The encoding of each type of lcm_types/ after its 8-byte hash: b, s, i, l
 * are 1, 2, 4, 8 bytes; S an LCM string (int32 length including a final
 * NUL); N, n, c an int32, int16, int8 count followed by its element in
 * parentheses; = the same element count again (a second array sized by the
 * same field).  A message must have exactly this layout, end included. */
static const struct {
    const char *channel, *type, *layout;
} layouts[] = {
    {"RUN_INFO", "run_info_t", "SSSSllliN(S)SSSlSSSS"},
    {"EVENT", "event_t", "lbiS"},
    {"GEOMETRY", "geometry_t", "lSc(Sbc(bn(lll)n(s))c(bbblll))N(b)"},
    {"JOINTS", "joints_t", "lN(i)"},
    {"LEARNER", "learner_state_t", "liin(s)n(l)"},
    {"INPUT", "module_input_t", "libiliiiiiiii"},
    {"NEIGHBOUR", "neighbour_msg_t", "llibibib"},
    {"POSES", "poses_t", "llllN(ic(lll)=(llll)c(l))"},
    {"REWARD", "reward_t", "lilllllN(b)"},
};

static const char *group_end(const char *s)
{
    for (int depth = 0;; s++)
        if (*s == '(')
            depth++;
        else if (*s == ')' && --depth == 0)
            return s;
}

static int fixed_width(char op)
{
    return op == 'b' ? 1 : op == 's' ? 2 : op == 'i' ? 4 : op == 'l' ? 8 : 0;
}

static int count_width(char op)
{
    return op == 'N' ? 4 : op == 'n' ? 2 : op == 'c' ? 1 : 0;
}

/* Walks the layout [s, e) over d from *pos: 0 if the bytes fit it. */
static int walk(const char *s, const char *e, const uint8_t *d, int len, int *pos)
{
    long last = 0;
    while (s < e) {
        char op = *s++;
        int w = fixed_width(op), cw = count_width(op);
        if (w) {
            if (len - *pos < w)
                return -1;
            *pos += w;
            continue;
        }
        if (op == 'S') {
            if (len - *pos < 4)
                return -1;
            int32_t l = (int32_t)(uint32_t)be(d + *pos, 4);
            *pos += 4;
            if (l < 1 || l > len - *pos || d[*pos + l - 1] != 0)
                return -1;
            *pos += l;
            continue;
        }
        long n = last;
        if (cw) {
            if (len - *pos < cw)
                return -1;
            uint64_t u = be(d + *pos, cw);
            n = cw == 4 ? (int32_t)(uint32_t)u : cw == 2 ? (int16_t)(uint16_t)u : (int8_t)(uint8_t)u;
            *pos += cw;
            if (n < 0 || n > CS_LOG_MAX_COUNT)
                return -1;
            last = n;
        } else if (op != '=') {
            return -1;
        }
        const char *ge = group_end(s);
        for (long k = 0; k < n; k++)
            if (walk(s + 1, ge, d, len, pos))
                return -1;
        s = ge + 1;
    }
    return 0;
}

int cs_log_is_project_channel(const char *channel)
{
    for (size_t i = 0; i < sizeof layouts / sizeof *layouts; i++)
        if (strcmp(channel, layouts[i].channel) == 0)
            return 1;
    return 0;
}

int64_t cs_log_sim_utime(const uint8_t *data)
{
    return (int64_t)be(data + 8, 8);
}

int cs_log_message_ok(const char *path, int64_t eventnum, const char *channel, const uint8_t *data,
                      int len, sh_err *err)
{
    for (size_t i = 0; i < sizeof layouts / sizeof *layouts; i++) {
        if (strcmp(channel, layouts[i].channel) != 0)
            continue;
        const char *l = layouts[i].layout;
        int pos = 8;
        if (len < 8 || walk(l, l + strlen(l), data, len, &pos) || pos != len)
            return sh_err_set(err, path, 0, "event %lld on channel %s is not a well-formed %s: the "
                              "log is corrupt " CS_LOG_FIX, (long long)eventnum, channel,
                              layouts[i].type);
        return 0;
    }
    return 0;
}
