#include "storage/attitude_run_store.h"

#include "core/error.h"

namespace ogns::storage {

namespace {

constexpr const char* kCols =
    "id, satellite_id, method, config_json, software_version, orbit_run_id, orbit_source, job_id, window_start_gps, "
    "window_end_gps, samples, valid_samples, rmse_deg, max_error_deg, compared_samples, created_by, created_at";

AttitudeRunRecord readRun(const Statement& q) {
  AttitudeRunRecord r;
  r.id = q.int64(0);
  r.satellite_id = q.int64(1);
  r.method = q.text(2);
  r.config_json = q.text(3);
  r.software_version = q.text(4);
  r.orbit_run_id = q.optInt64(5);
  r.orbit_source = q.text(6);
  r.job_id = q.optInt64(7);
  r.window_start_gps = q.real(8);
  r.window_end_gps = q.real(9);
  r.samples = q.int64(10);
  r.valid_samples = q.int64(11);
  r.rmse_deg = q.optReal(12);
  r.max_error_deg = q.optReal(13);
  r.compared_samples = q.optInt64(14);
  r.created_by = q.text(15);
  r.created_at = q.text(16);
  return r;
}

std::optional<Eigen::Vector3d> vec(const Statement& q, int c) {
  if (q.isNull(c)) return std::nullopt;
  return Eigen::Vector3d(q.real(c), q.real(c + 1), q.real(c + 2));
}

}  // namespace

std::int64_t AttitudeRunStore::save(const NewAttitudeRun& run, const std::vector<attitude::AttitudeState>& states,
                                    const std::vector<std::optional<double>>& error_deg) {
  if (run.method.empty()) throw Error(ErrorCode::kInvalidArgument, "an attitude run needs a method", {.field = "method"});
  if (!error_deg.empty() && error_deg.size() != states.size())
    throw Error(ErrorCode::kInvalidArgument, "error_deg must be empty or one per state", {.field = "error_deg"});
  for (std::size_t i = 1; i < states.size(); ++i) {
    if (!(states[i].t > states[i - 1].t))
      throw Error(ErrorCode::kInvalidArgument, "attitude states must increase in time", {.field = "states", .got = states[i].t.toIso8601(3)});
  }
  return db_.transaction([&] {
    Statement q = db_.prepare(
        "INSERT INTO attitude_runs(satellite_id, method, config_json, software_version, orbit_run_id, orbit_source, job_id, "
        "window_start_gps, window_end_gps, samples, valid_samples, rmse_deg, max_error_deg, compared_samples, created_by) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id");
    q.bind(1, run.satellite_id).bind(2, run.method).bind(3, run.config_json).bind(4, run.software_version);
    q.bind(5, run.orbit_run_id).bind(6, run.orbit_source).bind(7, run.job_id).bind(8, run.window_start_gps);
    q.bind(9, run.window_end_gps).bind(10, run.samples).bind(11, run.valid_samples).bind(12, run.rmse_deg);
    q.bind(13, run.max_error_deg).bind(14, run.compared_samples).bind(15, run.created_by);
    q.step();
    const std::int64_t id = q.int64(0);
    Statement in = db_.prepare("INSERT INTO attitude_run_inputs(run_id, file_id, role) VALUES (?, ?, ?) ON CONFLICT DO NOTHING");
    for (const AttitudeRunInput& i : run.inputs) {
      in.reset();
      in.bind(1, id).bind(2, i.file_id).bind(3, i.role);
      in.run();
    }
    Statement s = db_.prepare(
        "INSERT INTO attitude_states(run_id, t_gps, q_w, q_x, q_y, q_z, valid, bias_x_radps, bias_y_radps, bias_z_radps, "
        "sigma_x_rad, sigma_y_rad, sigma_z_rad, error_deg) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t k = 0; k < states.size(); ++k) {
      const attitude::AttitudeState& x = states[k];
      const Eigen::Vector4d qv = attitude::toScalarFirst(x.q_BN);
      s.reset();
      s.bind(1, id).bind(2, x.t.gpsSeconds()).bind(3, qv[0]).bind(4, qv[1]).bind(5, qv[2]).bind(6, qv[3]);
      s.bind(7, x.valid ? 1 : 0);
      for (int a = 0; a < 3; ++a) {
        if (x.b_gyro_B) s.bind(8 + a, (*x.b_gyro_B)[a]); else s.bindNull(8 + a);
        if (x.sigma_theta_B) s.bind(11 + a, (*x.sigma_theta_B)[a]); else s.bindNull(11 + a);
      }
      if (!error_deg.empty() && error_deg[k]) s.bind(14, *error_deg[k]); else s.bindNull(14);
      s.run();
    }
    return id;
  });
}

std::optional<AttitudeRunRecord> AttitudeRunStore::get(std::int64_t id) const {
  Statement q = db_.prepare(std::string("SELECT ") + kCols + " FROM attitude_runs WHERE id = ?");
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  AttitudeRunRecord r = readRun(q);
  Statement in = db_.prepare("SELECT file_id, role FROM attitude_run_inputs WHERE run_id = ? ORDER BY file_id");
  in.bind(1, id);
  while (in.step()) r.inputs.push_back({in.int64(0), in.text(1)});
  return r;
}

Page<AttitudeRunRecord> AttitudeRunStore::list(const PageRequest& page, std::optional<std::int64_t> satellite_id) const {
  const int limit = clampLimit(page.limit);
  Statement q = db_.prepare(std::string("SELECT ") + kCols +
                            " FROM attitude_runs WHERE id > ? AND (? IS NULL OR satellite_id = ?) ORDER BY id LIMIT ?");
  q.bind(1, page.after_id).bind(2, satellite_id).bind(3, satellite_id).bind(4, limit + 1);
  Page<AttitudeRunRecord> out;
  while (q.step()) out.items.push_back(readRun(q));
  if (static_cast<int>(out.items.size()) > limit) {
    out.items.pop_back();
    out.next_after_id = out.items.back().id;
  }
  return out;
}

std::vector<StoredAttitudeState> AttitudeRunStore::states(std::int64_t run_id, std::optional<Instant> t0,
                                                          std::optional<Instant> t1) const {
  Statement q = db_.prepare(
      "SELECT t_gps, q_w, q_x, q_y, q_z, valid, bias_x_radps, bias_y_radps, bias_z_radps, sigma_x_rad, sigma_y_rad, "
      "sigma_z_rad, error_deg FROM attitude_states WHERE run_id = ? AND (? IS NULL OR t_gps >= ?) AND (? IS NULL OR t_gps <= ?) "
      "ORDER BY t_gps");
  const std::optional<double> a = t0 ? std::optional<double>(t0->gpsSeconds()) : std::nullopt;
  const std::optional<double> b = t1 ? std::optional<double>(t1->gpsSeconds()) : std::nullopt;
  q.bind(1, run_id).bind(2, a).bind(3, a).bind(4, b).bind(5, b);
  std::vector<StoredAttitudeState> out;
  while (q.step()) {
    StoredAttitudeState s;
    s.state.t = Instant::fromGpsSeconds(q.real(0));
    s.state.q_BN = attitude::fromScalarFirst(q.real(1), q.real(2), q.real(3), q.real(4));
    s.state.valid = q.int64(5) != 0;
    s.state.b_gyro_B = vec(q, 6);
    s.state.sigma_theta_B = vec(q, 9);
    s.error_deg = q.optReal(12);
    out.push_back(std::move(s));
  }
  return out;
}

std::int64_t AttitudeRunStore::stateCount(std::int64_t run_id) const {
  Statement q = db_.prepare("SELECT count(*) FROM attitude_states WHERE run_id = ?");
  q.bind(1, run_id);
  q.step();
  return q.int64(0);
}

std::vector<std::int64_t> AttitudeRunStore::filesOverlapping(std::int64_t satellite_id, const std::string& format,
                                                             const Instant& t0, const Instant& t1) const {
  Statement q = db_.prepare(
      "SELECT id FROM input_files WHERE status = 'ingested' AND satellite_id = ? AND format = ? "
      "AND first_time_gps <= ? AND last_time_gps >= ? ORDER BY id");
  q.bind(1, satellite_id).bind(2, format).bind(3, t1.gpsSeconds()).bind(4, t0.gpsSeconds());
  std::vector<std::int64_t> out;
  while (q.step()) out.push_back(q.int64(0));
  return out;
}

}  // namespace ogns::storage
