/* Atomic outputs on what is not a plain new file: a FIFO or device is written
 * through (never replaced), a symlink stays a link and its target gets the
 * bytes, a folder is refused before anything is written, and a group of
 * outputs is all renamed into place or none. */
#include <errno.h>
#include <fcntl.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <cmocka.h>

#include "base/atomicfile.h"
#include "scratch_dir.h"

static int setup(void **state)
{
    (void)state;
    return scratch_make("atomicfile");
}

static int teardown(void **state)
{
    (void)state;
    return scratch_remove();
}

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    assert_int_equal(fclose(fp), 0);
}

static void assert_content(const char *path, const char *want)
{
    char got[256] = "";
    FILE *fp = fopen(path, "r");
    if (!fp)
        fail_msg("%s: %s", path, strerror(errno));
    size_t n = fread(got, 1, sizeof got - 1, fp);
    got[n] = '\0';
    fclose(fp);
    assert_string_equal(got, want);
}

/* How many entries of the scratch folder hold ".tmp." (leftover temporaries). */
static int temporaries_left(void)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        n += strstr(e->d_name, ".tmp.") != NULL;
    closedir(d);
    return n;
}

static void write_atomically(const char *path, const char *text)
{
    icg_error err;
    icg_atomic_file af;
    icg_status st = icg_atomic_open(&af, path, &err);
    if (st)
        fail_msg("open %s: %s", path, err.message);
    fputs(text, af.fp);
    if (icg_atomic_commit(&af, &err))
        fail_msg("commit %s: %s", path, err.message);
}

static void fifo_is_written_through_not_replaced(void **state)
{
    (void)state;
    char fifo[512];
    path_in_dir(fifo, sizeof fifo, "out.fifo");
    assert_int_equal(mkfifo(fifo, 0600), 0);
    /* A reader first (non-blocking, so opening it cannot wait for a writer),
     * so that opening the FIFO for writing does not block either. */
    int rd = open(fifo, O_RDONLY | O_NONBLOCK);
    assert_true(rd >= 0);
    write_atomically(fifo, "through the pipe\n");
    struct stat sb;
    assert_int_equal(lstat(fifo, &sb), 0);
    assert_true(S_ISFIFO(sb.st_mode));
    char got[64] = "";
    ssize_t n = read(rd, got, sizeof got - 1);
    close(rd);
    assert_true(n > 0);
    got[n] = '\0';
    assert_string_equal(got, "through the pipe\n");
    assert_int_equal(temporaries_left(), 0);
}

/* A private device node (root only: mknod), never the system's /dev/null. */
static void device_is_written_through_not_replaced(void **state)
{
    (void)state;
    char node[512];
    path_in_dir(node, sizeof node, "null");
    if (mknod(node, S_IFCHR | 0600, makedev(1, 3)) != 0)
        skip();
    write_atomically(node, "gone\n");
    struct stat sb;
    assert_int_equal(lstat(node, &sb), 0);
    assert_true(S_ISCHR(sb.st_mode));
    assert_int_equal(temporaries_left(), 0);
    unlink(node);
}

/* A private full device (the node of /dev/full, made in the scratch folder:
 * a broken writer must never get to replace the system's own). */
static void make_full_device(char *node, size_t size)
{
    path_in_dir(node, size, "full");
    if (mknod(node, S_IFCHR | 0600, makedev(1, 7)) != 0)
        skip();
}

/* A device that fails every write: the failure is reported. */
static void device_write_failure_is_reported(void **state)
{
    (void)state;
    char full[512];
    make_full_device(full, sizeof full);
    icg_error err;
    icg_atomic_file af;
    assert_int_equal(icg_atomic_open(&af, full, &err), ICG_OK);
    fputs("more than nothing\n", af.fp);
    assert_int_equal(icg_atomic_commit(&af, &err), ICG_ERR_IO);
    assert_non_null(strstr(err.message, "/full"));
    struct stat sb;
    assert_int_equal(lstat(full, &sb), 0);
    assert_true(S_ISCHR(sb.st_mode));
    unlink(full);
}

static void symlink_stays_a_link_and_its_target_is_replaced(void **state)
{
    (void)state;
    char real[512], link[512], sub[512], target[512];
    path_in_dir(real, sizeof real, "real.txt");
    path_in_dir(link, sizeof link, "link.txt");
    write_file(real, "old\n");
    assert_int_equal(symlink("real.txt", link), 0); /* relative to the link's folder */
    write_atomically(link, "new\n");
    struct stat sb;
    assert_int_equal(lstat(link, &sb), 0);
    assert_true(S_ISLNK(sb.st_mode));
    assert_content(real, "new\n");
    assert_int_equal(temporaries_left(), 0);

    /* a link whose target does not exist yet, in another folder */
    path_in_dir(sub, sizeof sub, "sub");
    assert_int_equal(mkdir(sub, 0700), 0);
    path_in_dir(target, sizeof target, "sub/made.txt");
    assert_int_equal(unlink(link), 0);
    assert_int_equal(symlink("sub/made.txt", link), 0);
    write_atomically(link, "made\n");
    assert_int_equal(lstat(link, &sb), 0);
    assert_true(S_ISLNK(sb.st_mode));
    assert_content(target, "made\n");
    assert_int_equal(temporaries_left(), 0);
    unlink(target);
    unlink(link);
    unlink(real);
    rmdir(sub);
}

static void folder_is_refused_before_anything_is_written(void **state)
{
    (void)state;
    char folder[512];
    path_in_dir(folder, sizeof folder, "out.exr");
    assert_int_equal(mkdir(folder, 0700), 0);
    icg_error err;
    assert_int_equal(icg_atomic_check(folder, "-o", &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "out.exr: is a folder"));
    icg_atomic_file af;
    assert_int_equal(icg_atomic_open(&af, folder, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "out.exr: is a folder"));
    assert_int_equal(temporaries_left(), 0);
    struct stat sb;
    assert_int_equal(lstat(folder, &sb), 0);
    assert_true(S_ISDIR(sb.st_mode));
    rmdir(folder);
}

static void check_accepts_new_files_and_refuses_missing_folders(void **state)
{
    (void)state;
    char path[512];
    icg_error err;
    path_in_dir(path, sizeof path, "new.exr");
    assert_int_equal(icg_atomic_check(path, "-o", &err), ICG_OK);
    assert_int_equal(icg_atomic_check(NULL, "-o", &err), ICG_OK);
    path_in_dir(path, sizeof path, "missing/new.exr");
    assert_int_equal(icg_atomic_check(path, "--stats", &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "--stats"));
    assert_int_equal(temporaries_left(), 0);
}

/* The second output cannot even be opened: the first is not renamed. */
static void group_with_a_failed_open_leaves_no_file(void **state)
{
    (void)state;
    char a[512], b[512];
    path_in_dir(a, sizeof a, "a.txt");
    path_in_dir(b, sizeof b, "missing/b.txt");
    icg_error err;
    icg_atomic_group g;
    icg_atomic_group_init(&g);
    icg_atomic_file *af = NULL;
    assert_int_equal(icg_atomic_group_open(&g, a, &af, &err), ICG_OK);
    fputs("a\n", af->fp);
    assert_int_not_equal(icg_atomic_group_open(&g, b, &af, &err), ICG_OK);
    icg_atomic_group_abort(&g);
    assert_int_equal(access(a, F_OK), -1);
    assert_int_equal(temporaries_left(), 0);
}

/* The last output fails while it is finished (a full device): the others
 * was complete, yet it is not renamed into place either. */
static void group_with_a_failed_write_leaves_no_file(void **state)
{
    (void)state;
    char a[512], old[512], full[512];
    make_full_device(full, sizeof full);
    path_in_dir(a, sizeof a, "a.txt");
    path_in_dir(old, sizeof old, "old.txt");
    write_file(old, "before\n");
    icg_error err;
    icg_atomic_group g;
    icg_atomic_group_init(&g);
    icg_atomic_file *af = NULL;
    assert_int_equal(icg_atomic_group_open(&g, a, &af, &err), ICG_OK);
    fputs("a\n", af->fp);
    assert_int_equal(icg_atomic_group_open(&g, old, &af, &err), ICG_OK);
    fputs("after\n", af->fp);
    assert_int_equal(icg_atomic_group_open(&g, full, &af, &err), ICG_OK);
    fputs("full\n", af->fp);
    assert_int_equal(icg_atomic_group_commit(&g, &err), ICG_ERR_IO);
    assert_non_null(strstr(err.message, "/full"));
    assert_int_equal(access(a, F_OK), -1);
    assert_content(old, "before\n");
    assert_int_equal(temporaries_left(), 0);
    unlink(old);
    unlink(full);
}

static void group_commit_renames_every_output(void **state)
{
    (void)state;
    char a[512], b[512];
    path_in_dir(a, sizeof a, "a.txt");
    path_in_dir(b, sizeof b, "b.txt");
    icg_error err;
    icg_atomic_group g;
    icg_atomic_group_init(&g);
    icg_atomic_file *af = NULL;
    assert_int_equal(icg_atomic_group_open(&g, a, &af, &err), ICG_OK);
    fputs("a\n", af->fp);
    assert_int_equal(icg_atomic_group_open(&g, b, &af, &err), ICG_OK);
    fputs("b\n", af->fp);
    assert_int_equal(access(a, F_OK), -1); /* nothing in place before the commit */
    if (icg_atomic_group_commit(&g, &err))
        fail_msg("%s", err.message);
    assert_content(a, "a\n");
    assert_content(b, "b\n");
    assert_int_equal(temporaries_left(), 0);
    unlink(a);
    unlink(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(fifo_is_written_through_not_replaced, setup, teardown),
        cmocka_unit_test_setup_teardown(device_is_written_through_not_replaced, setup, teardown),
        cmocka_unit_test_setup_teardown(device_write_failure_is_reported, setup, teardown),
        cmocka_unit_test_setup_teardown(symlink_stays_a_link_and_its_target_is_replaced, setup, teardown),
        cmocka_unit_test_setup_teardown(folder_is_refused_before_anything_is_written, setup, teardown),
        cmocka_unit_test_setup_teardown(check_accepts_new_files_and_refuses_missing_folders, setup, teardown),
        cmocka_unit_test_setup_teardown(group_with_a_failed_open_leaves_no_file, setup, teardown),
        cmocka_unit_test_setup_teardown(group_with_a_failed_write_leaves_no_file, setup, teardown),
        cmocka_unit_test_setup_teardown(group_commit_renames_every_output, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
