#include "ingest/grace_l1b_binary.h"

#include <zlib.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "ingest/common/line_source.h"

namespace ogns::ingest {

namespace {

// Inflates gzip content; plain content is returned as it is.
std::string inflated(const std::string& name, std::string_view bytes) {
  if (!looksGzip(bytes)) return std::string(bytes);
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw Error(ErrorCode::kInternal, "zlib inflateInit2 failed", {.file = name});
  std::string out;
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  zs.avail_in = static_cast<uInt>(bytes.size());
  char buf[65536];
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof buf;
    rc = inflate(&zs, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      inflateEnd(&zs);
      throw Error(ErrorCode::kParse, "corrupt gzip stream", {.file = name, .field = "gzip"});
    }
    out.append(buf, sizeof buf - zs.avail_out);
    if (rc == Z_OK && zs.avail_in == 0 && zs.avail_out != 0) {
      inflateEnd(&zs);
      throw Error(ErrorCode::kParse, "truncated gzip stream", {.file = name, .field = "gzip"});
    }
  }
  inflateEnd(&zs);
  return out;
}

// Offset of the first byte after the "END OF HEADER" line, or npos.
std::size_t bodyOffset(std::string_view b) {
  std::size_t line = 0;
  while (line < b.size()) {
    const std::size_t nl = b.find('\n', line);
    const std::string_view l = b.substr(line, nl == std::string_view::npos ? std::string_view::npos : nl - line);
    if (l.substr(0, 13) == "END OF HEADER" || l.substr(0, 15) == "# END OF HEADER") {
      return nl == std::string_view::npos ? b.size() : nl + 1;
    }
    if (nl == std::string_view::npos) break;
    line = nl + 1;
    // A header line is text: a NUL before END OF HEADER means it is missing.
    if (l.find('\0') != std::string_view::npos) break;
  }
  return std::string_view::npos;
}

// Big-endian reads from a record (bounds are checked by the caller).
std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}
double beDouble(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return std::bit_cast<double>(v);
}

}  // namespace

Gnv1bFile readGnv1bBytes(const std::string& name, std::string_view raw) {
  const std::string bytes = inflated(name, raw);
  const std::size_t body = bodyOffset(bytes);
  {
    // ASCII files (or a header without END OF HEADER, which the text reader
    // reports by line) go to the text reader.
    std::unique_ptr<TextLineSource> src =
        TextLineSource::fromMemory(name, std::string_view(bytes).substr(0, body == std::string::npos ? bytes.size() : body));
    const L1bHeader h = readL1bHeader(*src, true);
    if (!h.binary) return readGnv1b(TextLineSource::fromMemory(name, bytes));
  }
  Gnv1bFile f;
  f.source_name = name;
  {
    std::unique_ptr<TextLineSource> src = TextLineSource::fromMemory(name, std::string_view(bytes).substr(0, body));
    f.header = readL1bHeader(*src, true);
  }
  const std::int64_t header_lines = [&] {
    std::int64_t n = 0;
    for (std::size_t i = 0; i < body; ++i) n += bytes[i] == '\n' ? 1 : 0;
    return n;
  }();
  if (f.header.product != L1bProduct::kGnv1b) {
    throw Error(ErrorCode::kNotImplemented,
                "binary GRACE Level-1B product '" + f.header.file_type +
                    "' is not read (only binary GNV1B: no real binary GPS1B was at hand to check its "
                    "variable-length records against); convert it to ASCII with the GRACE archive's tools",
                {.file = name, .line = header_lines, .field = "FILE TYPE", .expected = "ipGNV1BF", .got = f.header.file_type});
  }
  const std::size_t n_bytes = bytes.size() - body;
  if (n_bytes % kGnv1bBinaryRecordBytes != 0) {
    throw Error(ErrorCode::kParse,
                "the binary GNV1B body is not a whole number of 103-byte records (" + std::to_string(n_bytes) +
                    " bytes after END OF HEADER: truncated or not GNV1B)",
                {.file = name,
                 .line = static_cast<std::int64_t>(n_bytes / kGnv1bBinaryRecordBytes) + 1,
                 .field = "record",
                 .expected = "a multiple of 103 bytes",
                 .got = std::to_string(n_bytes % kGnv1bBinaryRecordBytes) + " bytes left over"});
  }
  const std::size_t n = n_bytes / kGnv1bBinaryRecordBytes;
  f.records.reserve(n);
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + body);
  std::int64_t last = std::numeric_limits<std::int64_t>::min();
  static constexpr const char* kNames[12] = {"xpos", "ypos", "zpos", "xpos_err", "ypos_err", "zpos_err",
                                             "xvel", "yvel", "zvel", "xvel_err", "yvel_err", "zvel_err"};
  for (std::size_t k = 0; k < n; ++k, p += kGnv1bBinaryRecordBytes) {
    Gnv1bRecord r;
    r.line = static_cast<std::int64_t>(k + 1);
    auto fail = [&](int offset, const char* field, const std::string& msg, const std::string& expected,
                    const std::string& got) {
      throw Error(ErrorCode::kParse,
                  msg + " (binary record " + std::to_string(k + 1) + ", byte " +
                      std::to_string(body + k * kGnv1bBinaryRecordBytes + static_cast<std::size_t>(offset)) + ")",
                  {.file = name, .line = r.line, .column = offset + 1, .field = field, .expected = expected, .got = got});
    };
    r.gps_time = static_cast<std::int32_t>(be32(p));
    if (r.gps_time < 0) fail(0, "gps_time", "negative time tag", "GPS seconds since 2000-01-01 12:00 >= 0", std::to_string(r.gps_time));
    if (r.gps_time <= last) {
      fail(0, "gps_time", "records are not in strictly increasing time order", "> " + std::to_string(last),
           std::to_string(r.gps_time));
    }
    last = r.gps_time;
    const char id = static_cast<char>(p[4]);
    if (id < 'A' || id > 'D') fail(4, "GRACE_id", "bad satellite id", "A, B, C or D", std::to_string(static_cast<int>(p[4])));
    r.grace_id = id;
    const char frame = static_cast<char>(p[5]);
    if (frame != 'E' && frame != 'I') {
      fail(5, "coord_ref", "bad coordinate frame", "E (Earth-fixed) or I (inertial)", std::to_string(static_cast<int>(p[5])));
    }
    r.coord_ref = frame;
    double* dst[12] = {&r.pos_m[0],   &r.pos_m[1],   &r.pos_m[2],   &r.pos_err_m[0],   &r.pos_err_m[1],   &r.pos_err_m[2],
                       &r.vel_mps[0], &r.vel_mps[1], &r.vel_mps[2], &r.vel_err_mps[0], &r.vel_err_mps[1], &r.vel_err_mps[2]};
    for (int i = 0; i < 12; ++i) {
      *dst[i] = beDouble(p + 6 + 8 * i);
      // Positions and velocities must be numbers; the sigmas may hold any
      // "unknown" marker (0 or 1e33, kept as they are).
      const bool state = i < 3 || (i >= 6 && i < 9);
      if (state && !std::isfinite(*dst[i])) fail(6 + 8 * i, kNames[i], "not a finite number", "a finite float64", "non-finite");
    }
    r.qualflg = p[102];
    f.records.push_back(r);
  }
  return f;
}

Gnv1bFile readGnv1bBinaryFile(const std::string& path) {
  gzFile gz = gzopen(path.c_str(), "rb");
  if (!gz) throw Error(ErrorCode::kIo, std::string("cannot open file: ") + std::strerror(errno), {.file = path});
  std::string bytes;
  char buf[65536];
  for (;;) {
    const int got = gzread(gz, buf, sizeof buf);
    if (got < 0) {
      gzclose(gz);
      throw Error(ErrorCode::kParse, "corrupt gzip stream", {.file = path, .field = "gzip"});
    }
    if (got == 0) break;
    bytes.append(buf, static_cast<std::size_t>(got));
  }
  gzclose(gz);
  return readGnv1bBytes(path, bytes);
}

}  // namespace ogns::ingest
