/*
 * report_html.c: report.md to a self-contained report.html with cmark-gfm
 * (GitHub's fork of the CommonMark reference parser; its table extension
 * renders the report's tables).
 */
#include "cli.h"

#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm.h>
#include <stdlib.h>
#include <string.h>

static const char style[] =
    "<style>\n"
    "body{font-family:-apple-system,'Segoe UI',Helvetica,Arial,sans-serif;max-width:1100px;"
    "margin:2em auto;padding:0 1em;line-height:1.45;color:#222}\n"
    "table{border-collapse:collapse;margin:1em 0;font-size:0.92em}\n"
    "th,td{border:1px solid #bbb;padding:0.3em 0.6em}th{background:#f0f0f0}\n"
    "tr:nth-child(even) td{background:#fafafa}\n"
    "img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}\n"
    "code{background:#f4f4f4;padding:0 0.2em}\n"
    "strong{color:#a00}\n"
    "</style>\n";

int report_html(const char *dir, const char *md_text, size_t len) {
  cmark_gfm_core_extensions_ensure_registered();
  int opts = CMARK_OPT_DEFAULT;
  cmark_parser *p = cmark_parser_new(opts);
  if (!p) return -1;
  cmark_syntax_extension *table = cmark_find_syntax_extension("table");
  if (table) cmark_parser_attach_syntax_extension(p, table);
  cmark_parser_feed(p, md_text, len);
  cmark_node *doc = cmark_parser_finish(p);
  char *html = doc ? cmark_render_html(doc, opts, cmark_parser_get_syntax_extensions(p)) : NULL;
  int rc = -1;
  if (html) {
    OutFile o;
    if (out_open(&o, dir, "report.html") == 0) {
      fprintf(o.f, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
                   "<title>squama: reproduction of Marvi, Cook, Streator, Hu</title>\n%s</head>\n"
                   "<body>\n%s</body></html>\n",
              style, html);
      rc = out_commit(&o);
    }
    free(html);
  }
  if (doc) cmark_node_free(doc);
  cmark_parser_free(p);
  return rc;
}
