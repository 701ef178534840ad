/* test_hostile.c — crafted world inputs are refused with where they go wrong, and nothing is
 * crashed, hung, filled or replaced: a .bt whose tree bytes nest past OctoMap's 16 levels (its
 * recursive reader ran off the stack), a .bt cut inside a node, a .bt whose header size is not
 * its node count, a NUL byte inside an .asc number, an .asc header larger than the grid limit, a
 * FIFO given as a grid, a seabed that cannot fit in memory, and a .bt written over a device or a
 * FIFO. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "shoal_test.h"
#include "world/shoal_world.h"
#include "world_fixture.h"

static char dir[] = "/tmp/shoal_test_hostile_XXXXXX";

static void write_bytes(const char *path, const void *data, size_t n) {
    FILE *f = fopen(path, "wb");
    REQUIRE(f && fwrite(data, 1, n, f) == n && fclose(f) == 0, path);
}

/* The OctoMap header of a 1 m OcTree claiming `size` nodes: 62 bytes (29 + 10 + len("size N\n")
 * + 6 + 5 with N of 6 digits), after which the tree bytes start. */
static size_t bt_header(char *buf, size_t n, unsigned size) {
    int w = snprintf(buf, n, "# Octomap OcTree binary file\nid OcTree\nsize %06u\nres 1\ndata\n",
                     size);
    REQUIRE(w == 62, "the header is 62 bytes");
    return (size_t)w;
}

/* Build an octomap seabed from path; returns the status and formats the error into msg. */
static shoal_status load_bt(const char *path, char *msg, size_t n) {
    shoal_world_def *d = malloc(sizeof *d);
    REQUIRE(d, "memory");
    shoal_world_def_default(d);
    d->seabed = SHOAL_WORLD_SEABED_OCTOMAP;
    d->resolution_m = 0;
    snprintf(d->seabed_path, sizeof d->seabed_path, "%s", path);
    shoal_world *w = NULL;
    shoal_error err;
    memset(&err, 0, sizeof err);
    shoal_status st = shoal_world_create(d, &w, &err);
    shoal_error_format(&err, msg, n);
    if (!st) CHECK(w != NULL, "a world on success");
    shoal_world_destroy(w);
    free(d);
    return st;
}

static shoal_status load_asc(const char *path, char *msg, size_t n) {
    shoal_world_bathy b;
    memset(&b, 0, sizeof b);
    shoal_error err;
    memset(&err, 0, sizeof err);
    shoal_status st = shoal_world_bathy_load(path, SHOAL_WORLD_DEPTH, &b, &err);
    shoal_error_format(&err, msg, n);
    if (!st) shoal_world_bathy_free(&b);
    return st;
}

int main(void) {
    REQUIRE(mkdtemp(dir), "temporary directory");
    char path[256], msg[1024];
    char hdr[128];
    shoal_status st;

    /* 1. 100 000 nodes each with one inner child (03 00: child 0 has children): a chain 100 000
     * deep. The root is at byte 62 and the node at depth d at 62 + 2d, so the first node that
     * may not have inner children (depth 15) is at byte 92. */
    {
        const size_t h = bt_header(hdr, sizeof hdr, 200001);
        const size_t n = h + 2 * 100000;
        char *b = malloc(n);
        REQUIRE(b, "memory");
        memcpy(b, hdr, h);
        for (size_t i = 0; i < 100000; i++) b[h + 2 * i] = 0x03, b[h + 2 * i + 1] = 0x00;
        snprintf(path, sizeof path, "%s/deep.bt", dir);
        write_bytes(path, b, n);
        free(b);
        st = load_bt(path, msg, sizeof msg);
        CHECK(st == SHOAL_ERR_PARSE, "a 100 000-deep .bt is refused");
        CHECK(strstr(msg, "byte 92 (depth 15)") && strstr(msg, "at most 16 levels"), msg);
        remove(path);
    }
    /* 2. Truncated inside a node: a root whose child 0 is inner (03 00), then one byte. The
     * data ends at byte 62 + 2 + 1 = 65, inside the depth-1 node. */
    {
        const size_t h = bt_header(hdr, sizeof hdr, 2);
        char b[80];
        memcpy(b, hdr, h);
        b[h] = 0x03, b[h + 1] = 0x00, b[h + 2] = 0x02;
        snprintf(path, sizeof path, "%s/cut.bt", dir);
        write_bytes(path, b, h + 3);
        st = load_bt(path, msg, sizeof msg);
        CHECK(st == SHOAL_ERR_PARSE && strstr(msg, "ends at byte 65 inside a node at depth 1"),
              msg);
        remove(path);
    }
    /* 3. A one-voxel tree: 15 inner nodes in a chain (03 00), then the depth-15 node with one
     * occupied leaf child (02 00: child 0 = binary 10). Nodes: the root, 15 inner children and
     * the leaf = 17. With size 5 in the header it is refused; with 17 it reads, one voxel. The
     * depth-15 node may have leaf children (depth 16) but not inner ones (case 1). */
    {
        const size_t h = bt_header(hdr, sizeof hdr, 5);
        char b[128];
        memcpy(b, hdr, h);
        for (int i = 0; i < 15; i++) b[h + 2 * i] = 0x03, b[h + 2 * i + 1] = 0x00;
        b[h + 30] = 0x02, b[h + 31] = 0x00;
        snprintf(path, sizeof path, "%s/size.bt", dir);
        write_bytes(path, b, h + 32);
        st = load_bt(path, msg, sizeof msg);
        CHECK(st == SHOAL_ERR_PARSE && strstr(msg, "size 5") && strstr(msg, "holds 17 nodes"), msg);
        bt_header(hdr, sizeof hdr, 17);
        memcpy(b, hdr, h);
        write_bytes(path, b, h + 32);
        st = load_bt(path, msg, sizeof msg);
        CHECK(st == SHOAL_OK, msg);
        remove(path);
    }
    /* 4. A NUL inside a number of an .asc ("4\0 1" read as 4): refused where it is, line 7
     * column 2. */
    {
        static const char asc[] = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n"
                                  "10 11\n4\0 1\n";
        snprintf(path, sizeof path, "%s/nul.asc", dir);
        write_bytes(path, asc, sizeof asc - 1);
        st = load_asc(path, msg, sizeof msg);
        CHECK(st == SHOAL_ERR_PARSE && strstr(msg, "nul.asc:7:2: a NUL byte"), msg);
        remove(path);
    }
    /* 5. ncols 2e9: the message states the real limit. */
    {
        static const char asc[] = "ncols 2e9\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n";
        snprintf(path, sizeof path, "%s/wide.asc", dir);
        write_bytes(path, asc, sizeof asc - 1);
        st = load_asc(path, msg, sizeof msg);
        CHECK(st == SHOAL_ERR_RANGE && strstr(msg, "from 2 to 100000000 (got 2e+09)"), msg);
        remove(path);
    }
    /* 6. A FIFO as a grid: refused at once (opening it would wait for a writer forever). */
    {
        snprintf(path, sizeof path, "%s/fifo.asc", dir);
        REQUIRE(mkfifo(path, 0600) == 0, "mkfifo");
        st = load_asc(path, msg, sizeof msg);
        CHECK(st == SHOAL_ERR_IO && strstr(msg, "not a regular file (a FIFO)"), msg);
        st = load_bt(path, msg, sizeof msg);
        CHECK(st == SHOAL_ERR_IO && strstr(msg, "not a regular file (a FIFO)"), msg);
        remove(path);
    }
    /* 7. A seabed that cannot fit: 4000 x 4000 one-metre columns, 2 voxels thick, with a 1 GB
     * address-space limit. The estimate is at least 3.2e7 voxels x 48 bytes = 1.5 GB, so it is
     * refused before anything is allocated. (ASan reserves terabytes of address space, so the
     * limit cannot be set under it.) */
#if defined(__has_feature)
#if __has_feature(address_sanitizer) /* clang's spelling of __SANITIZE_ADDRESS__ */
#define HOSTILE_ASAN 1
#endif
#endif
#if !defined(__SANITIZE_ADDRESS__) && !defined(HOSTILE_ASAN)
    {
        fflush(NULL);
        pid_t pid = fork();
        REQUIRE(pid >= 0, "fork");
        if (pid == 0) {
            struct rlimit rl = {(rlim_t)1 << 30, (rlim_t)1 << 30};
            if (setrlimit(RLIMIT_AS, &rl) != 0) _exit(3);
            shoal_world_def *d = malloc(sizeof *d);
            if (!d) _exit(4);
            procedural(d, 2000, 50);
            shoal_world *w = NULL;
            shoal_error err;
            char m[1024];
            st = shoal_world_create(d, &w, &err);
            shoal_error_format(&err, m, sizeof m);
            fprintf(stderr, "%s\n", st ? m : "built");
            if (!(st == SHOAL_ERR_NOMEM && strstr(m, "the seabed needs about") &&
                  strstr(m, "4000 x 4000 columns, 2 voxels thick")))
                _exit(1);
            /* A 3-node .bt whose two leaves are depth-1 cubes of 32768 cells: its grid of
             * 32768 x 65536 columns (4 + 4 + 4 + 4 + 2 + 1 = 19 bytes each: the walk's top,
             * bottom and count, the top as a depth, the collision's column map, the flags;
             * 40.8 GB) is refused before it is allocated. */
            char h2[128], b2[80], p2[300];
            const size_t h = bt_header(h2, sizeof h2, 3);
            memcpy(b2, h2, h);
            b2[h] = 0x0A, b2[h + 1] = 0x00; /* children 0 and 1: occupied leaves */
            snprintf(p2, sizeof p2, "%s/huge_leaves.bt", dir);
            write_bytes(p2, b2, h + 2);
            st = load_bt(p2, m, sizeof m);
            remove(p2);
            fprintf(stderr, "%s\n", st ? m : "built");
            _exit(st == SHOAL_ERR_NOMEM && strstr(m, "top-of-seabed grid") &&
                          strstr(m, "needs about 40.8 GB")
                      ? 0
                      : 2);
        }
        int ws = 0;
        REQUIRE(waitpid(pid, &ws, 0) == pid, "wait");
        CHECK(WIFEXITED(ws) && WEXITSTATUS(ws) == 0,
              "a seabed or a grid over the memory limit is refused up front with the estimate");
    }
#endif
    /* 8. Writing a .bt over a symlink to /dev/null or over a FIFO is refused, and neither is
     * touched; a new name and a regular file are written. */
    {
        shoal_world_def *d = malloc(sizeof *d);
        REQUIRE(d, "memory");
        procedural(d, 10, 20);
        shoal_world *w = build(d);
        free(d);
        shoal_error err;
        struct stat sb;
        char link[300], fifo[300], reg[300];
        snprintf(link, sizeof link, "%s/null.bt", dir);
        snprintf(fifo, sizeof fifo, "%s/fifo.bt", dir);
        snprintf(reg, sizeof reg, "%s/plain.bt", dir);
        REQUIRE(symlink("/dev/null", link) == 0, "symlink");
        REQUIRE(mkfifo(fifo, 0600) == 0, "mkfifo");
        st = shoal_world_save_bt(w, link, &err);
        shoal_error_format(&err, msg, sizeof msg);
        CHECK(st == SHOAL_ERR_IO && strstr(msg, "will not replace a symbolic link"), msg);
        CHECK(lstat(link, &sb) == 0 && S_ISLNK(sb.st_mode), "the symlink is still a symlink");
        CHECK(stat("/dev/null", &sb) == 0 && S_ISCHR(sb.st_mode), "/dev/null is still a device");
        st = shoal_world_save_bt(w, fifo, &err);
        shoal_error_format(&err, msg, sizeof msg);
        CHECK(st == SHOAL_ERR_IO && strstr(msg, "will not replace a FIFO"), msg);
        CHECK(lstat(fifo, &sb) == 0 && S_ISFIFO(sb.st_mode), "the FIFO is still a FIFO");
        CHECK(shoal_world_save_bt(w, reg, &err) == SHOAL_OK, "a new name is written");
        CHECK(shoal_world_save_bt(w, reg, &err) == SHOAL_OK, "a regular file is replaced");
        CHECK(lstat(reg, &sb) == 0 && S_ISREG(sb.st_mode) && sb.st_size > 0, "a .bt written");
        remove(link);
        remove(fifo);
        remove(reg);
        shoal_world_destroy(w);
    }
    rmdir(dir);
    return shoal_test_finish("world_hostile");
}
