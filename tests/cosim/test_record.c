/* What a log records of an input file (cosim/cs_record.h): its text, its
 * sha256 (the FIPS 180-2 test vectors, not this code's output) and its
 * path as cs_path_record names it; -1 and a message naming the file and
 * the fix for a file that cannot be read, is too long or is not text, with
 * nothing left allocated. */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cosim/cs_path.h"
#include "cosim/cs_record.h"

#define SHA_ABC "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
#define SHA_EMPTY "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"

static char root[64], file[128];

static void make_root(void)
{
    snprintf(root, sizeof root, "/tmp/test_record.XXXXXX");
    cr_assert_not_null(mkdtemp(root));
    snprintf(file, sizeof file, "%s/robot.yaml", root);
}

static void remove_root(void)
{
    unlink(file);
    rmdir(root);
}

static void write_file(const void *data, size_t n)
{
    FILE *f = fopen(file, "wb");
    cr_assert_not_null(f);
    cr_assert_eq(fwrite(data, 1, n, f), n);
    cr_assert_eq(fclose(f), 0);
}

/* sh_err's "file: what": the message starts with the file's path. */
static void expect_names_file(const sh_err *err)
{
    size_t n = strlen(file);
    cr_expect(strncmp(err->msg, file, n) == 0 && err->msg[n] == ':', "%s", err->msg);
}

TestSuite(record, .init = make_root, .fini = remove_root);

Test(record, a_text_file_is_recorded_whole_with_its_sha256_and_path)
{
    write_file("abc", 3);
    cs_file_record r;
    sh_err err = {{0}};
    cr_assert_eq(cs_record_file(file, &r, &err), 0, "%s", err.msg);
    cr_expect_eq(r.len, 3);
    cr_expect_str_eq(r.text, "abc");
    cr_expect_str_eq(r.sha256, SHA_ABC);
    char expect[4096];
    cs_path_record(file, expect, sizeof expect);
    cr_expect_str_eq(r.path, expect);
    cr_expect_str_eq(r.path, "robot.yaml", "a file in no checkout, given absolute: its name");
    cs_record_free(&r);
    cr_expect_null(r.text);
}

Test(record, an_empty_file_is_text_too)
{
    write_file("", 0);
    cs_file_record r;
    sh_err err = {{0}};
    cr_assert_eq(cs_record_file(file, &r, &err), 0, "%s", err.msg);
    cr_expect_eq(r.len, 0);
    cr_expect_str_eq(r.sha256, SHA_EMPTY);
    cs_record_free(&r);
}

/* A file gone between the experiment's load and its record (the way a
 * run meets this path): -1, the file named, and no text. */
Test(record, a_missing_file_fails_naming_it)
{
    cs_file_record r;
    sh_err err = {{0}};
    cr_assert_eq(cs_record_file(file, &r, &err), -1);
    cr_expect_null(r.text);
    cr_expect(strstr(err.msg, "cannot open") && strstr(err.msg, "fix:"), "%s", err.msg);
    expect_names_file(&err);
}

Test(record, a_file_with_a_nul_byte_is_not_text)
{
    write_file("a\0b", 3);
    cs_file_record r;
    sh_err err = {{0}};
    cr_assert_eq(cs_record_file(file, &r, &err), -1);
    cr_expect_null(r.text, "freed on failure");
    cr_expect(strstr(err.msg, "NUL byte") && strstr(err.msg, "fix:"), "%s", err.msg);
    expect_names_file(&err);
}

Test(record, a_file_over_the_limit_is_refused_and_one_at_it_is_kept)
{
    char *big = malloc(CS_RECORD_MAX_TEXT + 1);
    cr_assert_not_null(big);
    memset(big, 'x', CS_RECORD_MAX_TEXT + 1);
    write_file(big, CS_RECORD_MAX_TEXT);
    cs_file_record r;
    sh_err err = {{0}};
    cr_expect_eq(cs_record_file(file, &r, &err), 0, "%s", err.msg);
    cr_expect_eq(r.len, CS_RECORD_MAX_TEXT);
    cs_record_free(&r);
    write_file(big, CS_RECORD_MAX_TEXT + 1);
    free(big);
    cr_assert_eq(cs_record_file(file, &r, &err), -1);
    cr_expect_null(r.text);
    cr_expect(strstr(err.msg, "at most 4194304 bytes"), "%s", err.msg);
}

Test(record, sha256_of_a_file_and_of_bytes)
{
    const char *m = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    write_file(m, strlen(m));
    char hex[CS_SHA256_HEX];
    sh_err err = {{0}};
    cr_assert_eq(cs_sha256_file(file, hex, &err), 0, "%s", err.msg);
    cr_expect_str_eq(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    cs_sha256_bytes("abc", 3, hex);
    cr_expect_str_eq(hex, SHA_ABC);
    unlink(file);
    cr_expect_eq(cs_sha256_file(file, hex, &err), -1);
    expect_names_file(&err);
}
