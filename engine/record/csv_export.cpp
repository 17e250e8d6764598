#include "record/csv_export.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>

#include "core/regular_file.hpp"

namespace vfix::record {

const char* const kCsvHeader =
    "t_s,x_m,y_m,z_m,qx,qy,qz,qw,contact_x_m,contact_y_m,contact_z_m,"
    "normal_x,normal_y,normal_z,fx_N,fy_N,fz_N,in_contact";

namespace {

// The shortest text that reads back as the same double (to_chars): exact,
// and 0.03 stays "0.03" rather than %.17g's "0.029999999999999999".
void put(std::FILE* out, double x) {
  char b[32];
  b[0] = ',';
  const auto r = std::to_chars(b + 1, b + sizeof b, x);
  std::fwrite(b, 1, static_cast<std::size_t>(r.ptr - b), out);
}
void put3(std::FILE* out, const std::array<double, 3>& v) {
  for (double x : v) put(out, x);
}

}  // namespace

bool write_csv(std::FILE* out, std::span<const ExplorationSample> samples) {
  std::fprintf(out, "%s\n", kCsvHeader);
  for (const ExplorationSample& s : samples) {
    // Nanoseconds are all a bag's stamp holds: print exactly those.
    std::fprintf(out, "%.9f", s.t);
    put3(out, s.tool_position_W);
    const auto& q = s.tool_orientation_W;
    for (double x : q) put(out, x);
    if (s.in_contact) {
      put3(out, s.contact_W);
      put3(out, s.normal_W);
    } else {
      std::fputs(",,,,,,", out);
    }
    put3(out, s.force_W);
    std::fprintf(out, ",%d\n", s.in_contact ? 1 : 0);
  }
  return std::ferror(out) == 0;
}

std::optional<CsvExport> export_csv(const std::filesystem::path& bag_path,
                                    const std::filesystem::path& csv_path, std::string* error) {
  BagReadError read_error;
  auto bag = read_bag(bag_path, &read_error);
  if (!bag) {
    *error = read_error.text();
    return std::nullopt;
  }
  // An existing FIFO or device is refused, not opened (it could block).
  FileError fe;
  FileDescriptor fd = open_output_file(csv_path, &fe);
  if (!fd) {
    *error = csv_path.string() + ": " + fe.message;
    return std::nullopt;
  }
  std::FILE* out = ::fdopen(fd.get(), "w");
  if (!out) {
    *error = csv_path.string() + ": cannot create: " + std::strerror(errno);
    return std::nullopt;
  }
  fd.release();  // fclose closes it
  const bool wrote = write_csv(out, bag->samples);
  const int write_errno = errno;
  const bool closed = std::fclose(out) == 0;
  if (!wrote || !closed) {
    *error = csv_path.string() + ": write failed: " + std::strerror(wrote ? errno : write_errno);
    return std::nullopt;
  }
  return CsvExport{std::move(*bag)};
}

}  // namespace vfix::record
