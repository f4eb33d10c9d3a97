/* status.c: names and sentences of the status codes, and the version. */
#include "core.h"
#include "squama_version.h"

static const char *const status_names[] = {
#define SQ_X_NAME(name, msg) #name,
    SQ_STATUS_LIST(SQ_X_NAME)
#undef SQ_X_NAME
};

static const char *const status_messages[] = {
#define SQ_X_MSG(name, msg) msg,
    SQ_STATUS_LIST(SQ_X_MSG)
#undef SQ_X_MSG
};

const char *sq_status_name(sqStatus s) {
  if ((int)s < 0 || s >= SQ_STATUS_COUNT) return "SQ_STATUS_UNKNOWN";
  return status_names[s];
}

const char *sq_status_message(sqStatus s) {
  if ((int)s < 0 || s >= SQ_STATUS_COUNT) return "unknown status";
  return status_messages[s];
}

const char *sq_version(void) { return SQUAMA_VERSION_STRING; }
const char *sq_git_revision(void) { return SQUAMA_GIT_REVISION; }
