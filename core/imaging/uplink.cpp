#include "core/imaging/uplink.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace ogns::imaging {

namespace {
std::string describe(const Pass& p, std::span<const std::string> names) {
  const std::string name = p.target < names.size() ? names[p.target] : "station " + std::to_string(p.target);
  char buf[64];
  std::snprintf(buf, sizeof buf, " (%.0f s above the mask)", p.durationSeconds());
  return name + " " + p.rise.toIso8601(0) + " .. " + p.set.toIso8601(0) + buf;
}
}  // namespace

UplinkChoice chooseUplinkContact(std::span<const Pass> contacts, std::span<const std::string> station_names,
                                 const Instant& first_command, double margin_s, double min_contact_s) {
  if (!std::isfinite(margin_s) || margin_s < 0.0) {
    throw Error(ErrorCode::kInvalidArgument, "uplink margin must be >= 0", {.field = "uplink_margin_s", .got = std::to_string(margin_s)});
  }
  if (!std::isfinite(min_contact_s) || min_contact_s < 0.0) {
    throw Error(ErrorCode::kInvalidArgument, "minimum contact must be >= 0", {.field = "min_contact_s", .got = std::to_string(min_contact_s)});
  }
  UplinkChoice c;
  c.needed_by = first_command - Duration::seconds(margin_s);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Pass& p = contacts[i];
    if (p.set > c.needed_by || p.durationSeconds() < min_contact_s) continue;
    if (!c.contact || p.set > contacts[*c.contact].set) c.contact = i;
  }
  if (c.contact) {
    c.ok = true;
    c.deadline = contacts[*c.contact].set;
    c.note = "uplink through " + describe(contacts[*c.contact], station_names) + ", deadline " + c.deadline.toIso8601(0) +
             ", before the first command at " + first_command.toIso8601(0);
    return c;
  }
  c.note = "no contact of at least " + std::to_string(static_cast<long long>(std::lround(min_contact_s))) +
           " s ends by " + c.needed_by.toIso8601(0) + " (first command " + first_command.toIso8601(0) + " minus " +
           std::to_string(static_cast<long long>(std::lround(margin_s))) + " s margin): a contact ending by " +
           c.needed_by.toIso8601(0) + " is needed";
  std::optional<std::size_t> first;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    if (!first || contacts[i].rise < contacts[*first].rise) first = i;
  }
  c.note += first ? "; the earliest contact is " + describe(contacts[*first], station_names) : "; no contact at all in the search span";
  return c;
}

}  // namespace ogns::imaging
