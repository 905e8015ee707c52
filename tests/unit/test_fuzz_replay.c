/* vdtest — replays the fuzz target's kept inputs (tests/fuzz/regressions/:
 * every input that ever crashed, leaked or hung a loader, once fixed) and
 * the real files as seeds through the same harness, in every build of the
 * unit tests (so under ASan/UBSan in `make asan`). A regression aborts. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../test.h"
#include "../fuzz/fuzz_config.c"

/* feed every regular file of dir; returns the count */
static int replay_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    int n = 0;
    struct dirent *e;
    char p[1024];
    static unsigned char buf[1 << 20];
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.')
            continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        FILE *f = fopen(p, "rb");
        if (!f)
            continue;
        size_t len = fread(buf, 1, sizeof buf, f);
        fclose(f);
        LLVMFuzzerTestOneInput(buf, len);
        n++;
    }
    closedir(d);
    return n;
}

/* the real files, each with its loader's mode byte, as seeds.sh makes them */
static int replay_real(const char *src, const char *sub, int mode)
{
    char dir[512], p[1024];
    snprintf(dir, sizeof dir, "%s/%s", src, sub);
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    int n = 0;
    struct dirent *e;
    static unsigned char buf[1 << 20];
    while ((e = readdir(d))) {
        size_t l = strlen(e->d_name);
        if (l < 6 || strcmp(e->d_name + l - 5, ".yaml") != 0)
            continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        FILE *f = fopen(p, "rb");
        if (!f)
            continue;
        buf[0] = (unsigned char)mode;
        size_t len = fread(buf + 1, 1, sizeof buf - 1, f);
        fclose(f);
        LLVMFuzzerTestOneInput(buf, len + 1);
        n++;
    }
    closedir(d);
    return n;
}

TEST(fuzz_replay)
{
    const char *src = vd_test_srcdir();
    setenv("VDTEST_SRCDIR", src, 0);
    LLVMFuzzerInitialize(NULL, NULL);
    char reg[512];
    snprintf(reg, sizeof reg, "%s/tests/fuzz/regressions", src);
    int nr = replay_dir(reg);
    int ns = replay_real(src, "vehicles", 0) + replay_real(src, "scenarios", 1) +
             replay_real(src, "scenarios/sweeps", 2) + replay_real(src, "golden", 3);
    vd_test_report("%d kept fuzz inputs and %d real files through the loaders", nr, ns);
    CHECK(ns >= 15); /* 2 vehicles, 11 scenarios, 2 sweeps, the tolerance file */
}
