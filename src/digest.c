/*
 * digest.c: SHA-256 of bytes and of files, through GNU Nettle (the hash
 * library GnuTLS is built on; small, with a stable API).  Run folders name
 * the path table they copied by its hash (run.ini path.sha256), and sweep
 * logs end every record with a checksum cut from it.
 */
#include "core.h"

#include <errno.h>
#include <nettle/sha2.h>
#include <stdio.h>
#include <string.h>

static void to_hex(const unsigned char *d, char hex[65]) {
  static const char digits[] = "0123456789abcdef";
  for (int i = 0; i < SHA256_DIGEST_SIZE; i++) {
    hex[2 * i] = digits[d[i] >> 4];
    hex[2 * i + 1] = digits[d[i] & 15];
  }
  hex[64] = '\0';
}

void sq_sha256_hex(const void *data, size_t n, char hex[65]) {
  struct sha256_ctx c;
  unsigned char d[SHA256_DIGEST_SIZE];
  sha256_init(&c);
  sha256_update(&c, n, data);
  sha256_digest(&c, sizeof d, d);
  to_hex(d, hex);
}

sqStatus sq_file_sha256(const char *path, char hex[65], char *err, size_t err_sz) {
  hex[0] = '\0';
  FILE *f = fopen(path, "rb");
  if (!f) {
    sq__err(err, err_sz, "%s: cannot open: %s", path, strerror(errno));
    return SQ_ERR_IO;
  }
  struct sha256_ctx c;
  sha256_init(&c);
  unsigned char buf[65536];
  size_t got;
  long long total = 0;
  while ((got = fread(buf, 1, sizeof buf, f)) > 0) {
    total += (long long)got;
    if (total > SQ_FILE_HASH_MAX_BYTES) { /* /dev/zero, or an endless pipe */
      fclose(f);
      sq__err(err, err_sz, "%s: more than %lld bytes", path, (long long)SQ_FILE_HASH_MAX_BYTES);
      return SQ_ERR_INPUT;
    }
    sha256_update(&c, got, buf);
  }
  int bad = ferror(f), e = errno;
  fclose(f);
  if (bad) {
    sq__err(err, err_sz, "%s: read error: %s", path, strerror(e)); /* a folder: EISDIR */
    return SQ_ERR_IO;
  }
  unsigned char d[SHA256_DIGEST_SIZE];
  sha256_digest(&c, sizeof d, d);
  to_hex(d, hex);
  return SQ_OK;
}
