/* cs_log: framing and array-count checks of LCM run logs. */
#include "cosim/cs_log.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "gaitlearn_log_check_t.h"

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

/* The walk over a log's events: where it is, and the CRCs of the events
 * since the last CHECKSUM (with their bytes and channels, for the message). */
typedef struct {
    FILE *f;
    const char *path;
    long size, pos;
    long long num;
    int64_t last_ts;
    uint8_t *buf; /* the event's channel and data */
    size_t cap;
    int n;              /* events since the last CHECKSUM (that one included) */
    long long first;    /* the first of them */
    uint32_t crc[CS_LOG_CHECK_EVERY];
    long at[CS_LOG_CHECK_EVERY];
    char channel[CS_LOG_CHECK_EVERY][CS_LOG_MAX_CHANNEL + 1];
    int checks;         /* CHECKSUM events seen */
    bool closed;        /* the last one was the log's closing CHECKSUM */
} scan;

#define FORMAT1 "a log of format 1, written before sim_host checked its logs, or not written by " \
                "sim_host (fix: run the experiment again with this sim_host, which writes format 2)"

uint32_t cs_log_event_crc(const char *channel, const uint8_t *data, int32_t datalen)
{
    uLong c = crc32(0L, (const Bytef *)channel, (uInt)strlen(channel));
    return (uint32_t)crc32(c, data, (uInt)datalen);
}

/* A CHECKSUM event: it must cover exactly the events since the previous
 * one, and each must have its CRC. */
static int check_sums(scan *s, long pos, const uint8_t *data, int len, sh_err *err)
{
    gaitlearn_log_check_t m;
    if (cs_log_message_ok(s->path, s->num, "CHECKSUM", data, len, err))
        return -1;
    if (gaitlearn_log_check_t_decode(data, 0, len, &m) < 0)
        return sh_err_set(err, s->path, 0, "event %lld at byte %ld on channel CHECKSUM cannot be "
                          "decoded: the log is corrupt " CS_LOG_FIX, s->num, pos);
    int rc = 0;
    if (m.format != CS_LOG_FORMAT)
        rc = sh_err_set(err, s->path, 0, "event %lld at byte %ld: log format %d, where this "
                        "sim_host reads format %d (fix: replay it with the sim_host that wrote it, "
                        "RUN_INFO's sim_host version, or run the experiment again)", s->num, pos,
                        (int)m.format, CS_LOG_FORMAT);
    else if (m.first_event != s->first || m.n_events != s->n)
        rc = sh_err_set(err, s->path, 0, "event %lld at byte %ld: its checksums are of events %lld "
                        "to %lld, but events %lld to %lld precede it: the log is corrupt " CS_LOG_FIX,
                        s->num, pos, (long long)m.first_event,
                        (long long)m.first_event + m.n_events - 1, s->first, s->num - 1);
    for (int i = 0; rc == 0 && i < s->n; i++)
        if ((uint32_t)m.crc32[i] != s->crc[i])
            rc = sh_err_set(err, s->path, 0, "event %lld at byte %ld (channel %s) does not match "
                            "its checksum in event %lld: the log is corrupt " CS_LOG_FIX,
                            s->first + i, s->at[i], s->channel[i], s->num);
    s->closed = m.last;
    gaitlearn_log_check_t_decode_cleanup(&m);
    s->checks++;
    s->first = s->num;
    s->n = 0;
    return rc;
}

/* The event just read: its CRC joins the block; a CHECKSUM closes it. */
static int account(scan *s, long pos, int chlen, int dlen, sh_err *err)
{
    const char *ch = (const char *)s->buf;
    char name[CS_LOG_MAX_CHANNEL + 1];
    memcpy(name, ch, (size_t)chlen);
    name[chlen] = 0;
    if (s->closed)
        return sh_err_set(err, s->path, 0, "event %lld at byte %ld comes after the CHECKSUM that "
                          "closed the log: the log is corrupt " CS_LOG_FIX, s->num, pos);
    const uint8_t *data = s->buf + chlen;
    uint32_t crc = cs_log_event_crc(name, data, dlen);
    if (strcmp(name, "CHECKSUM") == 0 && check_sums(s, pos, data, dlen, err))
        return -1;
    if (s->n == CS_LOG_CHECK_EVERY)
        return s->checks == 0
                   ? sh_err_set(err, s->path, 0, "no CHECKSUM in the first %d events: " FORMAT1,
                                CS_LOG_CHECK_EVERY)
                   : sh_err_set(err, s->path, 0, "events %lld to %lld carry no checksum (a "
                                "CHECKSUM follows every %d events): the log is corrupt " CS_LOG_FIX,
                                s->first, s->num, CS_LOG_CHECK_EVERY);
    s->crc[s->n] = crc;
    s->at[s->n] = pos;
    snprintf(s->channel[s->n], sizeof s->channel[0], "%s", name);
    s->n++;
    return 0;
}

/* One event at s->pos: its header, then its channel and data; advances
 * s->pos past the event. */
static int check_event(scan *s, sh_err *err)
{
    uint8_t h[HEADER_BYTES];
    const char *path = s->path;
    long long num = s->num;
    long pos = s->pos;
    if (s->size - pos < HEADER_BYTES || fread(h, 1, HEADER_BYTES, s->f) != HEADER_BYTES)
        return sh_err_set(err, path, 0, "event %lld at byte %ld: the file ends inside the event "
                          "header: the log is truncated (fix: use a complete run.lcmlog)", num, pos);
    if (be(h, 4) != LCM_MAGIC)
        return sh_err_set(err, path, 0, "byte %ld: no LCM event starts here (0x%08llx instead of "
                          "the magic 0x%08x): %s", pos, (unsigned long long)be(h, 4), LCM_MAGIC,
                          num ? "the log is corrupt " CS_LOG_FIX : "not an LCM log (fix: give the run.lcmlog of a run)");
    long long eventnum = (long long)be(h + 4, 8);
    int64_t ts = (int64_t)be(h + 12, 8);
    int32_t chlen = (int32_t)be(h + 20, 4), dlen = (int32_t)be(h + 24, 4);
    if (eventnum != num)
        return sh_err_set(err, path, 0, "event %lld at byte %ld is numbered %lld: the log is "
                          "corrupt " CS_LOG_FIX, num, pos, eventnum);
    if (ts < s->last_ts)
        return sh_err_set(err, path, 0, "event %lld at byte %ld: timestamp %lld us is before the "
                          "previous event's %lld us: the log is corrupt " CS_LOG_FIX, num, pos, (long long)ts,
                          (long long)s->last_ts);
    if (chlen < 1 || chlen > CS_LOG_MAX_CHANNEL)
        return sh_err_set(err, path, 0, "event %lld at byte %ld: channel name length %d is not "
                          "in [1, %d]: the log is corrupt " CS_LOG_FIX, num, pos, chlen, CS_LOG_MAX_CHANNEL);
    if (dlen < 0 || dlen > CS_LOG_MAX_DATA)
        return sh_err_set(err, path, 0, "event %lld at byte %ld: data length %d is not in "
                          "[0, %d]: the log is corrupt " CS_LOG_FIX, num, pos, dlen, CS_LOG_MAX_DATA);
    long end = pos + HEADER_BYTES + chlen + dlen;
    if (end > s->size)
        return sh_err_set(err, path, 0, "event %lld at byte %ld: its %d bytes of data run past the "
                          "end of the file (%ld bytes): the log is truncated (fix: use a complete "
                          "run.lcmlog)", num, pos, dlen, s->size);
    size_t need = (size_t)chlen + (size_t)dlen;
    if (need > s->cap) {
        uint8_t *b = realloc(s->buf, need);
        if (!b)
            return sh_err_set(err, path, 0, "event %lld at byte %ld does not fit in memory", num, pos);
        s->buf = b;
        s->cap = need;
    }
    if (fread(s->buf, 1, need, s->f) != need)
        return sh_err_set(err, path, 0, "event %lld at byte %ld cannot be read", num, pos);
    if (check_channel(path, num, pos, (const char *)s->buf, chlen, err) ||
        account(s, pos, chlen, dlen, err))
        return -1;
    s->last_ts = ts;
    s->pos = end;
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
    scan *s = rc == 0 ? calloc(1, sizeof *s) : NULL;
    if (rc == 0 && !s)
        rc = sh_err_set(err, path, 0, "out of memory for reading the log");
    if (s) {
        *s = (scan){.f = f, .path = path, .size = size};
        for (; rc == 0 && s->pos < size; s->num++)
            rc = check_event(s, err);
        if (rc == 0 && !s->closed)
            rc = s->checks == 0
                     ? sh_err_set(err, path, 0, "the log holds no CHECKSUM: " FORMAT1)
                     : sh_err_set(err, path, 0, "the log ends after event %lld (%ld bytes) without "
                                  "the CHECKSUM that closes a finished log: the log is truncated "
                                  "(fix: use a complete run.lcmlog)", s->num - 1, size);
        free(s->buf);
        free(s);
    }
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
    {"COMMANDS", "commands_t", "lN(i)=(l)"},
    {"LEARNER", "learner_state_t", "liin(s)n(l)"},
    {"INPUT", "module_input_t", "libiliiiiiiii"},
    {"NEIGHBOUR", "neighbour_msg_t", "llibibib"},
    {"POSES", "poses_t", "llllN(ic(lll)=(llll)c(l))"},
    {"REWARD", "reward_t", "lilllllN(b)"},
    {"CHECKSUM", "log_check_t", "lilbN(i)"},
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
