#include "storage/obs_epoch_codec.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/error.h"

namespace ogns::storage {

static_assert(std::endian::native == std::endian::little, "the packed epoch layout assumes a little-endian host");

namespace {

template <class T>
void put(std::vector<unsigned char>& out, T v) {
  const std::size_t n = out.size();
  out.resize(n + sizeof(T));
  std::memcpy(out.data() + n, &v, sizeof(T));
}

class Reader {
 public:
  Reader(const unsigned char* p, std::size_t n) : p_(p), end_(p + n) {}
  template <class T>
  T get(const char* what) {
    if (static_cast<std::size_t>(end_ - p_) < sizeof(T)) corrupt(what);
    T v;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  const unsigned char* take(std::size_t n, const char* what) {
    if (static_cast<std::size_t>(end_ - p_) < n) corrupt(what);
    const unsigned char* at = p_;
    p_ += n;
    return at;
  }
  bool done() const { return p_ == end_; }
  [[noreturn]] static void corrupt(const char* what) {
    throw Error(ErrorCode::kDatabase, std::string("stored observation epoch is corrupt: truncated at ") + what +
                                          " (run 'ogns db check'; re-ingest the file)");
  }

 private:
  const unsigned char* p_;
  const unsigned char* end_;
};

}  // namespace

void packObservationEpoch(const ObservationEpoch& ep, std::vector<unsigned char>& out) {
  if (ep.stride < 0 || ep.stride > 255) {
    throw Error(ErrorCode::kInvalidArgument, "an epoch with more than 255 observation types per satellite",
                {.field = "stride", .got = std::to_string(ep.stride)});
  }
  if (ep.satellites.size() > 65535) {
    throw Error(ErrorCode::kInvalidArgument, "an epoch with more than 65535 satellites");
  }
  out.clear();
  const auto stride = static_cast<std::size_t>(ep.stride);
  const std::size_t mask_bytes = (stride + 7) / 8;
  out.reserve(14 + ep.satellites.size() * (2 + mask_bytes + 9 * stride));
  out.push_back(kObsEpochCodecVersion);
  const Duration d = ep.t.sinceGpsEpoch();
  put<std::int64_t>(out, d.wholeSeconds());
  put<double>(out, d.fraction());
  out.push_back(static_cast<unsigned char>(stride));
  put<std::uint16_t>(out, static_cast<std::uint16_t>(ep.satellites.size()));
  for (const SatelliteId& s : ep.satellites) {
    out.push_back(static_cast<unsigned char>(s.system));
    out.push_back(static_cast<unsigned char>(s.prn));
  }
  for (std::size_t i = 0; i < ep.satellites.size(); ++i) {
    const std::size_t mask_at = out.size();
    out.resize(out.size() + mask_bytes, 0);
    for (std::size_t j = 0; j < stride; ++j) {
      const ObsValue& v = ep.values[i * stride + j];
      if (!v.present() && v.lli == 0 && v.ssi == 0) continue;
      out[mask_at + j / 8] = static_cast<unsigned char>(out[mask_at + j / 8] | (1u << (j % 8)));
      put<double>(out, v.value);
      out.push_back(static_cast<unsigned char>((v.lli & 0x0F) | ((v.ssi & 0x0F) << 4)));
    }
  }
}

void unpackObservationEpoch(const unsigned char* data, std::size_t size, ObservationEpoch& out) {
  Reader r(data, size);
  const auto version = r.get<std::uint8_t>("version");
  if (version != kObsEpochCodecVersion) {
    throw Error(ErrorCode::kDatabase, "stored observation epoch has packing version " + std::to_string(version) +
                                          ", this build reads " + std::to_string(kObsEpochCodecVersion) +
                                          " (upgrade ogns)");
  }
  const auto whole = r.get<std::int64_t>("time");
  const auto frac = r.get<double>("time");
  const auto stride = r.get<std::uint8_t>("stride");
  const auto n = r.get<std::uint16_t>("satellite count");
  out.reset(stride);
  out.t = Instant::fromGpsSinceEpoch(Duration::fromParts(whole, frac));
  const unsigned char* ids = r.take(2u * n, "satellite list");
  out.satellites.resize(n);
  out.values.assign(static_cast<std::size_t>(n) * stride, ObsValue{});
  for (std::size_t i = 0; i < n; ++i) {
    out.satellites[i] = SatelliteId{static_cast<GnssSystem>(ids[2 * i]), ids[2 * i + 1]};
  }
  const std::size_t mask_bytes = (stride + 7u) / 8u;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char* mask = r.take(mask_bytes, "presence mask");
    for (std::size_t j = 0; j < stride; ++j) {
      if (!(mask[j / 8] & (1u << (j % 8)))) continue;
      ObsValue& v = out.values[i * stride + j];
      v.value = r.get<double>("value");
      const auto flags = r.get<std::uint8_t>("LLI/SSI");
      v.lli = static_cast<std::uint8_t>(flags & 0x0F);
      v.ssi = static_cast<std::uint8_t>(flags >> 4);
    }
  }
  if (!r.done()) Reader::corrupt("end (trailing bytes)");
}

}  // namespace ogns::storage
