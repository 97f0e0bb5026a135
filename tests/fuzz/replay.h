/* replay.h - main() of a fuzz harness built without libFuzzer: runs
 * LLVMFuzzerTestOneInput over every file named on the command line, or
 * every file in a directory named there (names starting with '.' are
 * skipped).  The includer defines REPLAY_NAME. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

static int replay_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    unsigned char *buf;
    long len;
    if (!f) {
        fprintf(stderr, "%s: cannot open %s\n", REPLAY_NAME, path);
        return -1;
    }
    fseek(f, 0, SEEK_END);
    len = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc(len > 0 ? (size_t)len : 1);
    if (!buf || fread(buf, 1, (size_t)len, f) != (size_t)len) {
        fclose(f);
        free(buf);
        return -1;
    }
    fclose(f);
    LLVMFuzzerTestOneInput(buf, (size_t)len);
    free(buf);
    return 1;
}

int main(int argc, char **argv)
{
    int i, n = 0;
    for (i = 1; i < argc; i++) {
        struct stat st;
        if (stat(argv[i], &st) == 0 && S_ISDIR(st.st_mode)) {
            DIR *d = opendir(argv[i]);
            struct dirent *de;
            char p[4096];
            while (d && (de = readdir(d))) {
                if (de->d_name[0] == '.')
                    continue;
                snprintf(p, sizeof p, "%s/%s", argv[i], de->d_name);
                if (replay_file(p) < 0)
                    return 2;
                n++;
            }
            if (d)
                closedir(d);
        } else {
            if (replay_file(argv[i]) < 0)
                return 2;
            n++;
        }
    }
    fprintf(stderr, "%s replay: %d inputs, no crash\n", REPLAY_NAME, n);
    return n > 0 ? 0 : 2;
}
