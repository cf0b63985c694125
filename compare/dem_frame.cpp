#include "compare/dem_frame.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "io/hdf5.hpp"

namespace diefill::compare {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void damaged(const fs::path& file, const std::string& what) {
  throw std::runtime_error(fmt::format("{}: {} (a damaged frame; rerun `diefill dem STUDY`).", file.string(), what));
}

// The shape of every dataset the reader takes, checked before anything is read:
// a damaged file must not make the reader allocate or index by what it claims.
// Each dataset is `rows` long, with `columns` columns when that is not 0.
struct Expected {
  const char* name;
  int columns;  // 0: one-dimensional
  bool integer = false;  // 8-byte integers, else 8-byte floats
};

// Rows of each dataset (all must agree within a group); throws naming the file.
hsize_t checked_rows(const fs::path& file, const std::string& group, std::initializer_list<Expected> datasets) {
  // io::Hdf5File has no shape query without a read; ask HDF5 itself.
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) damaged(file, "not a readable HDF5 file");
  hsize_t file_bytes = 0;
  if (H5Fget_filesize(f, &file_bytes) < 0) file_bytes = 0;
  hsize_t rows = 0;
  bool first = true;
  std::string error;
  for (const Expected& e : datasets) {
    const std::string name = group + "/" + e.name;
    const hid_t set = H5Lexists(f, group.c_str(), H5P_DEFAULT) > 0 && H5Lexists(f, name.c_str(), H5P_DEFAULT) > 0
                          ? H5Dopen2(f, name.c_str(), H5P_DEFAULT)
                          : -1;
    if (set < 0) {
      error = "has no dataset " + name;
      break;
    }
    // DieFill writes 8-byte doubles and integers; any other type is damage, and
    // converting from it is where HDF5 itself can go wrong.
    const hid_t type = H5Dget_type(set);
    const bool typed = type >= 0 && H5Tget_class(type) == (e.integer ? H5T_INTEGER : H5T_FLOAT) && H5Tget_size(type) == 8;
    if (type >= 0) H5Tclose(type);
    if (!typed) {
      H5Dclose(set);
      error = fmt::format("dataset {} is not of 8-byte {}", name, e.integer ? "integers" : "floats");
      break;
    }
    const hid_t space = H5Dget_space(set);
    const int rank = space < 0 ? -1 : H5Sget_simple_extent_ndims(space);
    hsize_t dims[2] = {0, 0};
    const bool shaped = rank == (e.columns ? 2 : 1) && H5Sget_simple_extent_dims(space, dims, nullptr) == rank;
    if (space >= 0) H5Sclose(space);
    H5Dclose(set);
    if (!shaped || (e.columns && dims[1] != static_cast<hsize_t>(e.columns))) {
      error = e.columns ? fmt::format("dataset {} is not a table of {} columns", name, e.columns)
                        : fmt::format("dataset {} is not a list", name);
      break;
    }
    // DieFill writes whole, uncompressed datasets of 8-byte values: each must fit in the file.
    const hsize_t columns = e.columns ? static_cast<hsize_t>(e.columns) : 1;
    if (dims[0] > file_bytes / 8 / columns) {
      error = fmt::format("dataset {} claims {} rows, more than the file's {} bytes can hold", name, dims[0], file_bytes);
      break;
    }
    if (!first && dims[0] != rows) {
      error = fmt::format("datasets of {} have different lengths ({} has {} rows, not {})", group, name, dims[0], rows);
      break;
    }
    rows = dims[0];
    first = false;
  }
  H5Fclose(f);
  if (!error.empty()) damaged(file, error);
  return rows;
}

bool finite(std::span<const double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

// The particles of a frame (dim 2: disks, 3: spheres), checked whole first.
template <int dim>
void read_particles(const io::Hdf5File& f, const fs::path& chosen, dem::Particles<dim>& p) {
  using Vec = typename dem::Particles<dim>::Vec;
  constexpr int spin_columns = dim == 2 ? 0 : 3;
  const size_t n = checked_rows(chosen, "particles",
                                {{"id", 0, true}, {"position", dim}, {"velocity", dim}, {"spin", spin_columns},
                                 {"radius", 0}, {"mass", 0}});
  const auto ids = f.read_integers("particles/id");
  const auto position = f.read_doubles("particles/position");
  const auto velocity = f.read_doubles("particles/velocity");
  const auto spin = f.read_doubles("particles/spin");
  const auto radius = f.read_doubles("particles/radius");
  const auto mass = f.read_doubles("particles/mass");
  const size_t spin_size = dim == 2 ? 1 : 3;
  // The shapes were checked above; this guards against the file changing under us.
  if (ids.size() != n || position.size() != dim * n || velocity.size() != dim * n || spin.size() != spin_size * n ||
      radius.size() != n || mass.size() != n) {
    damaged(chosen, "particle datasets of different lengths");
  }
  if (!finite(position) || !finite(velocity) || !finite(spin)) damaged(chosen, "a particle position, velocity or spin is not finite");
  for (size_t i = 0; i < n; ++i) {
    if (!(radius[i] > 0.0 && std::isfinite(radius[i]) && mass[i] > 0.0 && std::isfinite(mass[i]))) {
      damaged(chosen, fmt::format("particle {} has radius {} and mass {}; both must be positive", ids[i], radius[i], mass[i]));
    }
  }
  for (size_t i = 0; i < n; ++i) {
    p.id.push_back(ids[i]);
    p.position.push_back(Eigen::Map<const Vec>(&position[dim * i]));
    p.velocity.push_back(Eigen::Map<const Vec>(&velocity[dim * i]));
    if constexpr (dim == 2) {
      p.spin.push_back(spin[i]);
    } else {
      p.spin.push_back(Eigen::Map<const Eigen::Vector3d>(&spin[3 * i]));
    }
    p.radius.push_back(radius[i]);
    p.mass.push_back(mass[i]);
    p.inertia.push_back(dem::Dimension<dim>::inertia(mass[i], radius[i]));
  }
}

template <int dim>
void read_contacts(const io::Hdf5File& f, const fs::path& chosen, std::vector<dem::ContactRecord<dim>>& contacts) {
  using Vec = typename dem::Particles<dim>::Vec;
  const size_t m = checked_rows(chosen, "contacts",
                                {{"kind", 0, true}, {"id_i", 0, true}, {"id_j", 0, true}, {"point", dim},
                                 {"normal", dim}, {"normal_force", 0}, {"shear_force", dim}});
  const auto kind = f.read_integers("contacts/kind");
  const auto id_i = f.read_integers("contacts/id_i");
  const auto id_j = f.read_integers("contacts/id_j");
  const auto point = f.read_doubles("contacts/point");
  const auto normal = f.read_doubles("contacts/normal");
  const auto normal_force = f.read_doubles("contacts/normal_force");
  const auto shear = f.read_doubles("contacts/shear_force");
  if (kind.size() != m || id_i.size() != m || id_j.size() != m || point.size() != dim * m ||
      normal.size() != dim * m || normal_force.size() != m || shear.size() != dim * m) {
    damaged(chosen, "contact datasets of different lengths");
  }
  if (!finite(point) || !finite(normal) || !finite(normal_force) || !finite(shear)) {
    damaged(chosen, "a contact's point, normal or force is not finite");
  }
  for (size_t c = 0; c < m; ++c) {
    if (kind[c] != 0 && kind[c] != 1) damaged(chosen, fmt::format("contact {} has kind {} (0: two particles, 1: a wall)", c, kind[c]));
    dem::ContactRecord<dim> r;
    r.wall = kind[c] == 1;
    r.id_i = id_i[c];
    r.id_j_or_wall = id_j[c];
    r.contact_point = Eigen::Map<const Vec>(&point[dim * c]);
    r.normal = Eigen::Map<const Vec>(&normal[dim * c]);
    r.normal_force = normal_force[c];
    r.shear_force = Eigen::Map<const Vec>(&shear[dim * c]);
    contacts.push_back(r);
  }
}

}  // namespace

DemFrame read_dem_frame(const fs::path& dem_dir, double time) {
  const fs::path frames = dem_dir / "frames";
  if (!fs::is_directory(frames)) {
    throw std::runtime_error(fmt::format("no DEM result in {}: {} does not exist. Run `diefill dem STUDY` first.",
                                         dem_dir.string(), frames.string()));
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(frames)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("frame_") && name.ends_with(".h5")) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error("no DEM frames in " + frames.string() + ". Run `diefill dem STUDY` first.");

  fs::path chosen = files.back();
  if (time >= 0.0) {
    double best = INFINITY;
    for (const fs::path& f : files) {
      const double t = io::Hdf5File::open_read(f).double_attribute("/", "time");
      if (std::abs(t - time) < best) {
        best = std::abs(t - time);
        chosen = f;
      }
    }
  }

  const io::Hdf5File f = io::Hdf5File::open_read(chosen);
  DemFrame frame;
  frame.path = chosen;
  frame.dimension = static_cast<int>(f.integer_attribute("/", "dimension"));
  frame.index = static_cast<int>(f.integer_attribute("/", "frame"));
  frame.time = f.double_attribute("/", "time");
  frame.cycle = static_cast<long>(f.integer_attribute("/", "cycle"));
  if (f.has_attribute("/", "particles_departed")) {
    frame.particles_departed = static_cast<long>(f.integer_attribute("/", "particles_departed"));
    frame.mass_departed = f.double_attribute("/", "mass_departed");
  }
  if (frame.dimension == 2) {
    read_particles(f, chosen, frame.particles);
    read_contacts(f, chosen, frame.contacts);
  } else if (frame.dimension == 3) {
    frame.depth = f.double_attribute("/", "depth");
    if (!(frame.depth > 0.0 && std::isfinite(frame.depth))) damaged(chosen, fmt::format("depth {} of a 3D frame", frame.depth));
    if (f.string_attribute("/", "front_back") == "periodic") frame.period_z = frame.depth;
    read_particles(f, chosen, frame.particles_3d);
    read_contacts(f, chosen, frame.contacts_3d);
  } else {
    damaged(chosen, fmt::format("dimension {} (2 or 3)", frame.dimension));
  }
  return frame;
}

double DemFrame::max_radius() const {
  double r_max = 0.0;
  for (double r : dimension == 3 ? particles_3d.radius : particles.radius) r_max = std::max(r_max, r);
  return r_max;
}

}  // namespace diefill::compare
