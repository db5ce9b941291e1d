#include "storage/span_limits.h"

namespace ogns::storage {

void raiseSpanLimit(Database& db, const char* name, double span_s) {
  Statement q = db.prepare(
      "INSERT INTO span_limits(name, max_span_s) VALUES (?, ?) "
      "ON CONFLICT(name) DO UPDATE SET max_span_s = max(span_limits.max_span_s, excluded.max_span_s)");
  q.bind(1, name).bind(2, span_s < 0 ? 0.0 : span_s);
  q.run();
}

double spanLimit(const Database& db, const char* name) {
  Statement q = db.prepare("SELECT max_span_s FROM span_limits WHERE name = ?");
  q.bind(1, name);
  return q.step() ? q.real(0) : 0.0;
}

}  // namespace ogns::storage
