/* io_table.h: the table reader's private side (io_table.c). */
#ifndef SQUAMA_IO_TABLE_H
#define SQUAMA_IO_TABLE_H

#include "core.h"

/* A row callback's answer for a header line: go on, and keep this line's
 * delimiter for the rest of the file (when the definition's is 0). */
#define SQ__TABLE_LOCK 2

#endif
