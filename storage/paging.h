#pragma once
// Keyset pagination for list queries: rows ordered by id, the next page
// starts after the last id returned. Stable under concurrent inserts, and
// O(limit) per page (no OFFSET scans).

#include <cstdint>
#include <optional>
#include <vector>

namespace ogns::storage {

struct PageRequest {
  std::int64_t after_id = 0;  // return rows with id > after_id
  int limit = 100;            // 1..1000
};

template <class T>
struct Page {
  std::vector<T> items;
  std::optional<std::int64_t> next_after_id;  // set when more rows may follow
};

inline int clampLimit(int limit) { return limit < 1 ? 1 : (limit > 1000 ? 1000 : limit); }

// Every row of a store's keyset-paged list(PageRequest), page by page
// (1,000 rows each): for the CLI's `list` commands and the API's lookups
// over all satellites.
template <class Store>
auto listAll(Store& store) {
  decltype(store.list(PageRequest{}).items) all;
  PageRequest page{0, 1000};
  for (;;) {
    auto p = store.list(page);
    all.insert(all.end(), p.items.begin(), p.items.end());
    if (!p.next_after_id) break;
    page.after_id = *p.next_after_id;
  }
  return all;
}

}  // namespace ogns::storage
