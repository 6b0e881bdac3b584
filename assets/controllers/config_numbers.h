/* config_numbers.h: reads a plugin's config when it is a flat JSON object of numbers,
 * {"kp": 4e5, "ki": 4e4}, into named doubles. Header-only, shared by the examples here. A key
 * not in the table, a value that is not a number, or text that is not such an object is
 * refused with a message (create() returns it to hstsim, which reports it under
 * controller.plugin.config). */
#ifndef HSTSIM_CONFIG_NUMBERS_H
#define HSTSIM_CONFIG_NUMBERS_H

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct config_number {
  const char* key;
  double* value;
};

static const char* config_skip_space(const char* p) {
  while (*p && isspace((unsigned char)*p)) ++p;
  return p;
}

/* 0 when every key was known and every value a number; else 1 with the reason in err. */
static int config_numbers(const char* json, struct config_number* table, int n, char* err, size_t err_size) {
  const char* p = config_skip_space(json);
  if (*p != '{') {
    snprintf(err, err_size, "expected a JSON object of numbers");
    return 1;
  }
  p = config_skip_space(p + 1);
  if (*p == '}') return 0;
  for (;;) {
    char key[64];
    size_t len = 0;
    int i;
    char* end;
    if (*p != '"') {
      snprintf(err, err_size, "expected a key in quotes");
      return 1;
    }
    ++p;
    while (*p && *p != '"' && len + 1 < sizeof key) key[len++] = *p++;
    key[len] = '\0';
    if (*p != '"') {
      snprintf(err, err_size, "a key is too long or not closed");
      return 1;
    }
    p = config_skip_space(p + 1);
    if (*p != ':') {
      snprintf(err, err_size, "expected ':' after \"%s\"", key);
      return 1;
    }
    p = config_skip_space(p + 1);
    for (i = 0; i < n; ++i)
      if (strcmp(table[i].key, key) == 0) break;
    if (i == n) {
      snprintf(err, err_size, "unknown key \"%s\"", key);
      return 1;
    }
    *table[i].value = strtod(p, &end);
    if (end == p) {
      snprintf(err, err_size, "\"%s\" must be a number", key);
      return 1;
    }
    p = config_skip_space(end);
    if (*p == '}') return 0;
    if (*p != ',') {
      snprintf(err, err_size, "expected ',' or '}' after \"%s\"", key);
      return 1;
    }
    p = config_skip_space(p + 1);
  }
}

#endif
