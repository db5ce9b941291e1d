#pragma once
// Upload deadline of a schedule (issue 16): the uplink package (the GPS
// receiver commands and the attitude commands, time-tagged) must be on
// board before its first command. The contact that carries it is the
// LATEST ground-station contact (a pass of the satellite above the
// station's elevation mask, core/flyby/exact_predictor.h with the station
// as the site) that
//   - lasts at least min_contact_s above the mask, and
//   - ends no later than first_command - margin_s;
// its set time is the upload deadline. Without one the schedule cannot be
// uploaded in time; the note then names the contact that would be needed
// (one ending by first_command - margin) and the first contact after the
// search start that exists (too late or too short).

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/flyby/pass.h"
#include "core/time/instant.h"

namespace ogns::imaging {

struct UplinkChoice {
  bool ok = false;
  std::optional<std::size_t> contact;  // index into the contacts given
  Instant needed_by;                   // first_command - margin
  Instant deadline;                    // the chosen contact's set (ok only)
  std::string note;
};

// contacts: passes whose `target` indexes station_names. Error(kInvalidArgument)
// for a negative margin / minimum contact.
UplinkChoice chooseUplinkContact(std::span<const Pass> contacts, std::span<const std::string> station_names,
                                 const Instant& first_command, double margin_s, double min_contact_s);

}  // namespace ogns::imaging
