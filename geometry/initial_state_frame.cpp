// A DieFill frame (frames/frame_NNNNNN.h5, format diefill-dem-frame-1,
// docs/dem.md "Output") as an initial state: its particles' ids, positions,
// radii, velocities and spins.
#include <fmt/format.h>

#include "geometry/initial_state.hpp"
#include "io/hdf5.hpp"

namespace diefill::geometry {

namespace {

constexpr const char* frame_format = "diefill-dem-frame-1";

// A dataset of n rows of `columns` values (columns 1: a plain list).
std::vector<double> rows(const io::Hdf5File& f, const std::string& name, std::size_t n, std::size_t columns) {
  std::vector<hsize_t> shape;
  std::vector<double> values = f.read_doubles(name, &shape);
  const bool fits =
      columns == 1 ? shape.size() == 1 && shape[0] == n : shape.size() == 2 && shape[0] == n && shape[1] == columns;
  if (!fits) {
    throw InitialStateError(fmt::format("{}: the frame's {} is not {} x {}, as {} particles of its dimension need",
                                        f.path().string(), name, n, columns, n));
  }
  return values;
}

}  // namespace

InitialState read_dem_frame(const std::filesystem::path& file) {
  try {
    const io::Hdf5File f = io::Hdf5File::open_read(file);
    const std::string format = f.has_attribute("/", "format") ? f.string_attribute("/", "format") : "";
    if (format != frame_format) {
      throw InitialStateError(fmt::format("{}: an HDF5 file, but no DieFill frame: its format attribute is {}, not {}",
                                          file.string(), format.empty() ? "absent" : "\"" + format + "\"",
                                          frame_format));
    }
    InitialState state;
    state.format = "DieFill frame";
    state.dimension = static_cast<int>(f.integer_attribute("/", "dimension"));
    if (state.dimension != 2 && state.dimension != 3) {
      throw InitialStateError(
          fmt::format("{}: the frame's dimension is {}, not 2 or 3", file.string(), state.dimension));
    }
    const std::vector<int64_t> ids = f.read_integers("particles/id");
    const std::size_t n = ids.size(), d = static_cast<std::size_t>(state.dimension);
    const std::vector<double> position = rows(f, "particles/position", n, d);
    const std::vector<double> velocity = rows(f, "particles/velocity", n, d);
    const std::vector<double> spin = rows(f, "particles/spin", n, d == 2 ? 1 : 3);
    const std::vector<double> radius = rows(f, "particles/radius", n, 1);
    for (std::size_t i = 0; i < n; ++i) {
      InitialParticle p;
      p.id = ids[i];
      p.radius = radius[i];
      for (std::size_t a = 0; a < d; ++a) {
        p.position[a] = position[i * d + a];
        p.velocity[a] = velocity[i * d + a];
      }
      if (d == 2) {
        p.spin.z() = spin[i];  // a disk turns about z
      } else {
        p.spin = Eigen::Vector3d(spin[3 * i], spin[3 * i + 1], spin[3 * i + 2]);
      }
      state.particles.push_back(p);
    }
    return state;
  } catch (const InitialStateError&) {
    throw;
  } catch (const std::runtime_error& e) {  // the HDF5 layer's: a damaged file, a missing dataset
    throw InitialStateError(fmt::format("{}: not a readable DieFill frame: {}", file.string(), e.what()));
  }
}

}  // namespace diefill::geometry
