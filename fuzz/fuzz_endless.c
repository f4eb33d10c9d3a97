/* fuzz_endless.c: inputs without an end.  Each input is written again and
 * again into a pipe, for as long as the reader reads (no size cap here);
 * the readers must stop on their own limits at once and refuse it: a run
 * file (1 MiB), a sweep file, a measurement table (100 000 rows, 201 024
 * lines) and the table reader itself.  A reader that hangs is caught by
 * libFuzzer's -timeout; one that accepts an endless input aborts. */
#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <squama/squama.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
  const uint8_t *data;
  size_t size;
  int fd;
} Feed;

static void *feed(void *arg) {
  Feed *f = arg;
  /* the input repeated into a block of at least 64 KiB, written over and over */
  size_t reps = f->size ? (65536 + f->size - 1) / f->size : 0, n = reps * f->size;
  uint8_t *block = malloc(n ? n : 1);
  if (!block) abort();
  for (size_t r = 0; r < reps; r++) memcpy(block + r * f->size, f->data, f->size);
  while (n > 0) {
    size_t off = 0;
    while (off < n) {
      ssize_t w = write(f->fd, block + off, n - off);
      if (w < 0) {
        if (errno == EINTR) continue;
        close(f->fd); /* the reader is gone (EPIPE) */
        free(block);
        return NULL;
      }
      off += (size_t)w;
    }
  }
  close(f->fd); /* an empty input is not endless: EOF */
  free(block);
  return NULL;
}

static int any_row(void *user, const sqTableLine *line, char *err, size_t err_sz) {
  (void)user;
  (void)line;
  (void)err;
  (void)err_sz;
  return 0;
}

/* Run reader k on the endless input; returns its status. */
static sqStatus read_endless(const uint8_t *data, size_t size, int k) {
  int p[2];
  if (pipe(p) != 0) abort();
  Feed f = {data, size, p[1]};
  pthread_t t;
  if (pthread_create(&t, NULL, feed, &f) != 0) abort();
  char path[64], err[1024];
  snprintf(path, sizeof path, "/dev/fd/%d", p[0]);
  sqStatus st;
  sqRun *run = NULL;
  sqSweep *sw = NULL;
  sqLoadCellRow *rows = NULL;
  int n;
  switch (k) {
  case 0: st = sq_run_load(path, &run, err, sizeof err); break;
  case 1: st = sq_sweep_load(path, &run, &sw, err, sizeof err); break;
  case 2: st = sq_read_load_cell_table(path, &rows, &n, err, sizeof err); break;
  default: st = sq_table_scan(path, NULL, any_row, NULL, err, sizeof err); break;
  }
  close(p[0]); /* the writer's next write fails: it stops */
  pthread_join(t, NULL);
  sq_sweep_free(sw);
  sq_run_free(run);
  sq_free(rows);
  return st;
}

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  signal(SIGPIPE, SIG_IGN);
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size == 0) return 0;
  for (int k = 0; k < 4; k++)
    if (read_endless(data, size, k) == SQ_OK) abort(); /* an endless input was accepted */
  return 0;
}
