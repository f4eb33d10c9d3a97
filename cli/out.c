/*
 * out.c: output that is never left half-written (the text it carries and
 * the signal handlers are in out_text.c).
 *
 * A single file (OutFile, out_open/out_commit) is written to a temporary
 * name beside it (.NAME.tmp.PID), flushed to disk and renamed.  A whole
 * output folder (OutDir, docs/robustness.md "Nothing half-written") is
 * written as a hidden sibling folder (.BASE.tmp.PID) and put in place at
 * the end with one rename: onto a missing or empty folder a plain rename,
 * onto a folder holding an earlier output an atomic exchange
 * (renameat2 RENAME_EXCHANGE), after which the sibling holds the old output
 * and is removed.  A failure or a kill at any moment leaves the complete
 * earlier output or the complete new one; leftovers of a killed process
 * (its PID no longer runs) are removed by the next command that writes
 * there.
 *
 * Every write, flush to disk, rename, mkdir and removal passes through
 * out_fault(), where the tests inject I/O errors (SQUAMA_FAIL_IO=N: the
 * N-th operation fails, N+ : it and all later ones) or a kill
 * (SQUAMA_KILL_IO=N), as SQLite's I/O-error tests do; SQUAMA_IO_TRACE=1
 * prints the count of operations at exit.
 */
#define _GNU_SOURCE /* fopencookie, renameat2 */
#include "cli.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <fnmatch.h>
#include <ftw.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- injected faults (tests only; off unless the variables are set) ---- */

static long fault_ops, fault_fail_at = -1, fault_kill_at = -1;
static int fault_persistent, fault_ready;

static void fault_report(void) { cli_err("squama-io: %ld operations\n", fault_ops); }

int out_fault(void) {
  if (!fault_ready) {
    fault_ready = 1;
    const char *v = getenv("SQUAMA_FAIL_IO");
    if (v && *v) {
      char *end;
      fault_fail_at = strtol(v, &end, 10);
      fault_persistent = *end == '+';
    }
    if ((v = getenv("SQUAMA_KILL_IO")) && *v) fault_kill_at = strtol(v, NULL, 10);
    if ((v = getenv("SQUAMA_IO_TRACE")) && *v == '1') atexit(fault_report);
  }
  long n = ++fault_ops;
  if (n == fault_kill_at) raise(SIGKILL);
  if (n == fault_fail_at || (fault_persistent && fault_fail_at > 0 && n > fault_fail_at)) {
    errno = ENOSPC;
    return -1;
  }
  return 0;
}

int out_write_all(int fd, const void *buf, size_t n) {
  const char *p = buf;
  if (out_fault() != 0) { /* as a full disk does: part of it, then the error */
    int e = errno;
    if (n / 2 > 0 && write(fd, p, n / 2) < 0) e = errno;
    errno = e;
    return -1;
  }
  while (n > 0) {
    ssize_t w = write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    p += w;
    n -= (size_t)w;
  }
  return 0;
}

static int f_rename(const char *from, const char *to) {
  return out_fault() != 0 ? -1 : rename(from, to);
}
int out_rename(const char *from, const char *to) { return f_rename(from, to); }

static int f_fsync_path(const char *path) {
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  int r = out_fault() != 0 ? -1 : fsync(fd);
  int e = errno;
  close(fd);
  errno = e;
  return r;
}
int out_fsync_path(const char *path) { return f_fsync_path(path); }

/* ---- folders ---------------------------------------------------------- */

static int out_errno; /* why the last out_mkdir_p failed */

const char *out_reason(void) { return strerror(out_errno); }

int out_mkdir_p(const char *dir) {
  char buf[4096];
  size_t n = strlen(dir);
  out_errno = ENAMETOOLONG;
  if (n == 0 || n >= sizeof buf) return -1;
  memcpy(buf, dir, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] == '/' || buf[i] == '\0') {
      char c = buf[i];
      buf[i] = '\0';
      struct stat sb;
      if (stat(buf, &sb) != 0) {
        if (out_fault() != 0 || (mkdir(buf, 0777) != 0 && errno != EEXIST)) {
          out_errno = errno;
          return -1;
        }
      }
      if (stat(buf, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        out_errno = ENOTDIR;
        return -1;
      }
      buf[i] = c;
    }
  }
  return 0;
}

int out_refuse_file(const char *dir, const char *cmd) {
  if (!dir[0]) {
    cli_err("squama %s: --out '': a folder needs a name\n", cmd);
    return 1;
  }
  struct stat sb;
  if (stat(dir, &sb) == 0 && !S_ISDIR(sb.st_mode)) {
    cli_err("squama %s: --out %s is a file, not a folder\n", cmd, dir);
    return 1;
  }
  return 0;
}

int out_exists(const char *dir, const char *name) {
  char p[8400];
  struct stat sb;
  snprintf(p, sizeof p, "%s/%s", dir, name);
  return stat(p, &sb) == 0 && S_ISREG(sb.st_mode);
}

static int rm_entry(const char *path, const struct stat *sb, int type, struct FTW *ftw) {
  (void)sb;
  (void)ftw;
  if (out_fault() != 0) return -1;
  /* a folder it could not read (FTW_DNR) is removed as a folder too, so a
   * failure says why (not empty, no permission) rather than "Is a directory" */
  return type == FTW_DP || type == FTW_DNR ? rmdir(path) : unlink(path);
}

/* Remove a folder and everything in it, not following links. */
static int remove_tree(const char *path) {
  return nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS) == 0 ? 0 : -1;
}

/* The PID at the end of a leftover's name (".NAME.tmp.PID"), if that
 * process no longer runs; 0 if it runs or the name is not a leftover. */
static long dead_owner(const char *name, const char *prefix) {
  size_t n = strlen(prefix);
  if (strncmp(name, prefix, n) != 0) return 0;
  const char *p = name + n;
  if (strncmp(p, "tmp.", 4) == 0)
    p += 4;
  else if (strncmp(p, "old.", 4) == 0)
    p += 4;
  else
    return 0;
  char *end;
  long pid = strtol(p, &end, 10);
  if (end == p || *end || pid <= 0) return 0;
  if (pid == (long)getpid() || kill((pid_t)pid, 0) == 0 || errno == EPERM) return 0;
  return pid;
}

/* Leftovers of killed processes in dir: .NAME.tmp.PID files and folders
 * (prefix "."), or those of one folder (prefix ".BASE.").  Whatever cannot
 * be removed stays for a later command. */
static void clean_stale(const char *dir, const char *prefix, int any_name) {
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *e;
  while ((e = readdir(d))) {
    const char *name = e->d_name;
    if (name[0] != '.' || !strcmp(name, ".") || !strcmp(name, "..")) continue;
    char pre[4200];
    if (any_name) { /* ".NAME.": up to the last ".tmp." */
      const char *t = strstr(name, ".tmp.");
      if (!t) continue;
      const char *u;
      while ((u = strstr(t + 1, ".tmp."))) t = u;
      snprintf(pre, sizeof pre, "%.*s.", (int)(t - name), name);
    } else {
      snprintf(pre, sizeof pre, "%s", prefix);
    }
    if (!dead_owner(name, pre)) continue;
    char path[8400];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    struct stat sb;
    if (lstat(path, &sb) != 0) continue;
    if (S_ISDIR(sb.st_mode))
      remove_tree(path);
    else if (out_fault() == 0)
      unlink(path);
  }
  closedir(d);
}

void out_clean_stale(const char *dir) { clean_stale(dir, ".", 1); }

/* Whether name is one of the patterns (fnmatch), or a leftover. */
static int known_name(const char *name, const char *const *names) {
  if (name[0] == '.' && (strstr(name, ".tmp.") || strstr(name, ".old."))) return 1; /* a kill's */
  for (int i = 0; names && names[i]; i++)
    if (fnmatch(names[i], name, FNM_PERIOD) == 0) return 1;
  return 0;
}

int out_refuse_foreign(const char *dir, const char *cmd, const char *const *names,
                       const char *why) {
  DIR *dd = opendir(dir);
  if (!dd) {
    cli_err("squama %s: cannot read folder %s: %s\n", cmd, dir, strerror(errno));
    return EXIT_RUNTIME;
  }
  struct dirent *e;
  int foreign = 0;
  while (!foreign && (e = readdir(dd)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && !known_name(e->d_name, names)) {
      cli_err("squama %s: --out %s holds %s, which squama %s does not write: %s; choose another "
              "folder, or empty this one\n",
              cmd, dir, e->d_name, cmd, why);
      foreign = 1;
    }
  closedir(dd);
  return foreign ? EXIT_INPUT : EXIT_OK;
}

int out_dir_begin(OutDir *d, const char *dir, const char *cmd, const char *const *names) {
  memset(d, 0, sizeof *d);
  snprintf(d->cmd, sizeof d->cmd, "%s", cmd);
  if (out_refuse_file(dir, cmd)) return EXIT_INPUT; /* an empty name, or a file */
  if (snprintf(d->dir, sizeof d->dir, "%s", dir) >= (int)sizeof d->dir - 64) {
    cli_err("squama %s: --out %.80s...: the name is too long\n", cmd, dir);
    return EXIT_INPUT;
  }
  struct stat sb;
  int existed = stat(dir, &sb) == 0;
  if (existed && !S_ISDIR(sb.st_mode)) {
    cli_err("squama %s: --out %s is a file, not a folder\n", cmd, dir);
    return EXIT_INPUT;
  }
  char real[PATH_MAX];
  real[0] = '\0';
  if (!existed) { /* the folder itself appears at the commit, whole: only its parents now */
    char parent[PATH_MAX];
    snprintf(parent, sizeof parent, "%s", dir);
    size_t len = strlen(parent);
    while (len > 1 && parent[len - 1] == '/') parent[--len] = '\0';
    char *sl = strrchr(parent, '/'), base[NAME_MAX + 1];
    if (snprintf(base, sizeof base, "%s", sl ? sl + 1 : parent) >= (int)sizeof base) {
      cli_err("squama %s: --out %s: the name is too long\n", cmd, dir);
      return EXIT_INPUT;
    }
    if (sl == parent)
      parent[1] = '\0'; /* "/name" */
    else if (sl)
      *sl = '\0';
    else
      snprintf(parent, sizeof parent, ".");
    if (!strcmp(base, ".") || !strcmp(base, "..")) {
      /* NEW/. or missing/..: made as written, then taken as it resolves */
      if (out_mkdir_p(dir) != 0) {
        cli_err("squama %s: cannot create folder %s: %s\n", cmd, dir, out_reason());
        return EXIT_RUNTIME;
      }
      existed = 1;
    } else {
      char rp[PATH_MAX];
      struct stat rb;
      if (out_mkdir_p(parent) != 0) {
        cli_err("squama %s: cannot create folder %s: %s\n", cmd, parent, out_reason());
        return EXIT_RUNTIME;
      }
      if (!realpath(parent, rp)) {
        cli_err("squama %s: --out %s: %s\n", cmd, dir, strerror(errno));
        return EXIT_RUNTIME;
      }
      if (snprintf(real, sizeof real, "%s/%s", strcmp(rp, "/") ? rp : "", base) >= (int)sizeof real) {
        cli_err("squama %s: --out %s: the name is too long\n", cmd, dir);
        return EXIT_INPUT;
      }
      /* the name may resolve to what exists (missing/../DIR, a dangling link) */
      if (lstat(real, &rb) == 0) {
        if (!S_ISDIR(rb.st_mode)) {
          cli_err("squama %s: --out %s is %s, not a folder\n", cmd, dir,
                  S_ISLNK(rb.st_mode) ? "a link to nothing" : "a file");
          return EXIT_INPUT;
        }
        existed = 1;
      }
    }
  }
  if (existed) { /* it may hold only what an earlier `squama CMD` wrote there */
    const char *at = real[0] ? real : dir;
    int rc = out_refuse_foreign(at, cmd, names, "the folder would be replaced as a whole");
    if (rc != EXIT_OK) return rc;
    char rr[PATH_MAX];
    if (!realpath(at, rr)) {
      cli_err("squama %s: --out %s: %s\n", cmd, dir, strerror(errno));
      return EXIT_RUNTIME;
    }
    snprintf(real, sizeof real, "%s", rr);
  }
  if (strcmp(real, "/") == 0) {
    cli_err("squama %s: --out %s: the root folder cannot be an output folder\n", cmd, dir);
    out_dir_abort(d);
    return EXIT_INPUT;
  }
  char *slash = strrchr(real, '/');
  if (snprintf(d->real, sizeof d->real, "%s", real) >= (int)sizeof d->real ||
      snprintf(d->base, sizeof d->base, "%s", slash + 1) >= (int)sizeof d->base) {
    cli_err("squama %s: --out %s: the name is too long\n", cmd, dir);
    out_dir_abort(d);
    return EXIT_INPUT;
  }
  *slash = '\0';
  snprintf(d->parent, sizeof d->parent, "%s", real[0] ? real : "/");
  char prefix[sizeof d->base + 2];
  snprintf(prefix, sizeof prefix, ".%s.", d->base);
  clean_stale(d->parent, prefix, 0);
  snprintf(d->tmp, sizeof d->tmp, "%s/.%s.tmp.%ld", real, d->base, (long)getpid());
  struct stat tb;
  if (lstat(d->tmp, &tb) == 0) remove_tree(d->tmp); /* this process's own, from a failure */
  if (out_fault() != 0 || mkdir(d->tmp, 0777) != 0) {
    cli_err("squama %s: cannot write in %s: %s\n", cmd, d->parent, strerror(errno));
    d->tmp[0] = '\0';
    out_dir_abort(d);
    return EXIT_RUNTIME;
  }
  d->open = 1;
  return EXIT_OK;
}

int out_dir_file(const OutDir *d, OutFile *o, const char *name) {
  return out_open_as(o, d->tmp, name, d->dir);
}

/* Put d->tmp in place of d->real; afterwards d->tmp holds what was there
 * (or nothing). */
static int swap_in(OutDir *d) {
  if (f_rename(d->tmp, d->real) == 0) return 0; /* it was missing or empty */
  if (errno != ENOTEMPTY && errno != EEXIST) return -1;
  if (out_fault() != 0) return -1;
  if (renameat2(AT_FDCWD, d->tmp, AT_FDCWD, d->real, RENAME_EXCHANGE) == 0) return 0;
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) return -1;
  /* a file system without the exchange: two renames; a kill between them
   * leaves the earlier output at .BASE.old.PID and the new at .BASE.tmp.PID */
  char old[sizeof d->tmp];
  snprintf(old, sizeof old, "%s/.%s.old.%ld", strcmp(d->parent, "/") ? d->parent : "", d->base,
           (long)getpid());
  if (f_rename(d->real, old) != 0) return -1;
  if (f_rename(d->tmp, d->real) != 0) {
    int e = errno;
    rename(old, d->real);
    errno = e;
    return -1;
  }
  snprintf(d->tmp, sizeof d->tmp, "%s", old);
  return 0;
}

int out_dir_commit(OutDir *d) {
  if (!d->open) return -1;
  if (f_fsync_path(d->tmp) != 0 || swap_in(d) != 0) {
    cli_err("squama %s: cannot write %s: %s; the folder is as it was\n", d->cmd, d->dir,
            strerror(errno));
    out_dir_abort(d);
    return -1;
  }
  d->open = 0;
  f_fsync_path(d->parent); /* the new name on disk; a failure here loses nothing now */
  struct stat sb;
  if (lstat(d->tmp, &sb) == 0 && remove_tree(d->tmp) != 0) /* the earlier output */
    cli_err(
            "squama %s: warning: %s is in place, but its earlier contents stay in %s (%s: "
            "e.g. another owner's files); remove that folder by hand\n",
            d->cmd, d->dir, d->tmp, strerror(errno));
  return 0;
}

void out_dir_abort(OutDir *d) {
  if (d->open && d->tmp[0]) {
    struct stat sb;
    if (lstat(d->tmp, &sb) == 0) remove_tree(d->tmp);
  }
  d->open = 0;
}

/* ---- files ------------------------------------------------------------ */

typedef struct {
  int fd;
  int err; /* errno of the first failed write */
} Sink;

static ssize_t sink_write(void *c, const char *buf, size_t n) {
  Sink *s = c;
  if (s->err) return 0;
  if (out_write_all(s->fd, buf, n) != 0) {
    s->err = errno ? errno : EIO;
    return 0;
  }
  return (ssize_t)n;
}

static int sink_close(void *c) {
  Sink *s = c;
  int r = s->fd >= 0 ? close(s->fd) : 0;
  free(s);
  return r;
}

int out_open(OutFile *o, const char *dir, const char *name) { return out_open_as(o, dir, name, dir); }

int out_open_as(OutFile *o, const char *dir, const char *name, const char *shown_dir) {
  memset(o, 0, sizeof *o);
  if (snprintf(o->path, sizeof o->path, "%s/%s", dir, name) >= (int)sizeof o->path ||
      snprintf(o->tmp, sizeof o->tmp, "%s/.%s.tmp.%ld", dir, name, (long)getpid()) >=
          (int)sizeof o->tmp) {
    cli_err("%s: cannot write %s/%s: the name is too long\n", cli_prefix(), shown_dir, name);
    return -1;
  }
  snprintf(o->shown, sizeof o->shown, "%s/%s", shown_dir, name);
  Sink *s = malloc(sizeof *s);
  int fd = -1;
  if (!s || out_fault() != 0 ||
      (fd = open(o->tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666)) < 0) {
    cli_err("%s: cannot write %s: %s\n", cli_prefix(), o->shown, strerror(s ? errno : ENOMEM));
    free(s);
    return -1;
  }
  s->fd = fd;
  s->err = 0;
  cookie_io_functions_t io = {NULL, sink_write, NULL, sink_close};
  o->f = fopencookie(s, "w", io);
  if (!o->f) {
    close(fd);
    free(s);
    remove(o->tmp);
    cli_err("%s: cannot write %s: %s\n", cli_prefix(), o->shown, strerror(ENOMEM));
    return -1;
  }
  o->sink = s;
  return 0;
}

int out_commit(OutFile *o) {
  Sink *s = o->sink;
  int bad = fflush(o->f) != 0 || ferror(o->f) || s->err;
  int e = s->err ? s->err : errno;
  if (!bad && (out_fault() != 0 || fsync(s->fd) != 0)) {
    bad = 1;
    e = errno;
  }
  if (fclose(o->f) != 0 && !bad) {
    bad = 1;
    e = errno;
  }
  o->f = NULL;
  o->sink = NULL;
  if (!bad && f_rename(o->tmp, o->path) != 0) {
    bad = 1;
    e = errno;
  }
  if (bad) {
    cli_err("%s: cannot write %s: %s\n", cli_prefix(), o->shown, strerror(e ? e : EIO));
    unlink(o->tmp);
    return -1;
  }
  return 0;
}

void out_abort(OutFile *o) {
  if (o->f) fclose(o->f);
  o->f = NULL;
  o->sink = NULL;
  if (o->tmp[0]) unlink(o->tmp);
}

int out_copy(const char *from, OutDir *d, const char *name, char *err, size_t err_sz) {
  return out_copy_into(from, d->tmp, d->dir, name, err, err_sz);
}

int out_copy_into(const char *from, const char *dir, const char *shown, const char *name,
                  char *err, size_t err_sz) {
  FILE *in = fopen(from, "rb");
  if (!in) {
    snprintf(err, err_sz, "%s: cannot open: %s", from, strerror(errno));
    return -1;
  }
  OutFile o;
  if (out_open_as(&o, dir, name, shown) != 0) { /* it said why */
    fclose(in);
    if (err_sz) err[0] = '\0';
    return -1;
  }
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, in)) > 0) fwrite(buf, 1, n, o.f);
  int rerr = ferror(in);
  fclose(in);
  if (rerr) {
    out_abort(&o);
    snprintf(err, err_sz, "%s: read error", from);
    return -1;
  }
  if (out_commit(&o) != 0) { /* it said why */
    if (err_sz) err[0] = '\0';
    return -1;
  }
  return 0;
}
