#include "dem/io/frame.hpp"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "dem/dimension.hpp"
#include "dem/io/flat_arrays.hpp"
#include "dem/io/vtk_files.hpp"
#include "geometry/study_file.hpp"
#include "io/atomic_write.hpp"
#include "io/hdf5.hpp"

namespace diefill::dem {

namespace {

template <int dim>
std::vector<size_t> id_order(const Particles<dim>& p) {
  std::vector<size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p.id[a] < p.id[b]; });
  return order;
}

// Net contact force on each particle (memory order), for colouring.
template <int dim>
std::vector<typename Particles<dim>::Vec> contact_force_sums(const Particles<dim>& p,
                                                             const std::vector<ContactRecord<dim>>& contacts) {
  using Vec = typename Particles<dim>::Vec;
  std::unordered_map<int64_t, size_t> index_of;
  for (size_t i = 0; i < p.size(); ++i) index_of[p.id[i]] = i;
  std::vector<Vec> sum(p.size(), Vec::Zero());
  for (const auto& c : contacts) {
    const Vec on_i = force_on_i(c);
    sum[index_of.at(c.id_i)] += on_i;
    if (!c.wall) sum[index_of.at(c.id_j_or_wall)] -= on_i;
  }
  return sum;
}

// The independent components of a symmetric stress, and their names.
inline std::vector<double> stress_components(const Eigen::Matrix2d& s) { return {s(0, 0), s(1, 1), s(0, 1)}; }
inline std::vector<double> stress_components(const Eigen::Matrix3d& s) {
  return {s(0, 0), s(1, 1), s(2, 2), s(0, 1), s(0, 2), s(1, 2)};
}
template <int dim>
std::vector<std::string> stress_columns() {
  if constexpr (dim == 2) {
    return {"xx", "yy", "xy"};
  } else {
    return {"xx", "yy", "zz", "xy", "xz", "yz"};
  }
}

// The far end of a contact's branch from particle i's centre `a`: the other
// centre, or the wall's contact point. A pair that touches across a periodic
// boundary is drawn the short way: to the image of j beyond the contact point.
template <int dim>
typename Particles<dim>::Vec branch_end(const ContactRecord<dim>& c, const typename Particles<dim>::Vec& a,
                                        const Particles<dim>& p, const std::unordered_map<int64_t, size_t>& index_of) {
  if (c.wall) return c.contact_point;
  const size_t i = index_of.at(c.id_i), j = index_of.at(c.id_j_or_wall);
  const auto& b = p.position[j];
  if ((b - a).norm() <= p.radius[i] + p.radius[j]) return b;
  const double to_point = (c.contact_point - a).norm();  // r_i - overlap / 2
  return c.contact_point + c.normal * (p.radius[j] - p.radius[i] + to_point);
}

// Centre components then radius of a measurement circle or sphere.
template <typename Ball>
std::vector<double> ball_geometry(const Ball& b) {
  std::vector<double> g;
  append_flat(g, b.centre);
  g.push_back(b.radius);
  return g;
}
template <int dim>
const char* ball_columns() {
  return dim == 2 ? "x,y,radius" : "x,y,z,radius";
}
// HDF5 group and CSV word: circles in 2D, spheres in 3D.
template <int dim>
const char* ball_name() {
  return dim == 2 ? "circles" : "spheres";
}

CircleMeasurement measure_ball(const MeasurementCircle& c, const Study&, const Particles<2>& p,
                               const std::vector<ContactRecord<2>>& contacts) {
  return measure_circle(c, p, contacts);
}
SphereMeasurement measure_ball(const MeasurementSphere& s, const Study& study, const Particles<3>& p,
                               const std::vector<ContactRecord<3>>& contacts) {
  return measure_sphere(s, p, contacts, study.die.periodic_depth ? study.die.depth : 0.0);
}
RegionFill measure_box(const Box& box, const Study&, const Particles<2>& p) { return measure_region(box, p); }
RegionFill measure_box(const Box& box, const Study& study, const Particles<3>& p) {
  return measure_region(box, p, study.die.depth);
}

}  // namespace

template <int dim>
FrameMeasurements<dim> measure_frame(const Study& study, const Particles<dim>& particles,
                                     const std::vector<ContactRecord<dim>>& contacts) {
  FrameMeasurements<dim> m;
  for (const Circle& c : study.measurement_circles()) {
    typename FrameMeasurements<dim>::Ball ball;
    if constexpr (dim == 2) {
      ball.centre = c.centre;
    } else {
      ball.centre = Eigen::Vector3d(c.centre.x(), c.centre.y(), 0.5 * study.die.depth);
    }
    ball.radius = c.radius;
    m.balls.push_back(ball);
    m.ball_results.push_back(measure_ball(ball, study, particles, contacts));
  }
  for (const Region& r : study.die.regions) {
    m.region_names.push_back(r.name);
    m.region_boxes.push_back(r.box);
    m.region_results.push_back(measure_box(r.box, study, particles));
  }
  return m;
}

template <int dim>
void write_measurement_csvs(const std::filesystem::path& dem_dir, const FrameInfo& info,
                            const FrameMeasurements<dim>& m) {
  const std::string name = ball_name<dim>();
  std::string balls = fmt::format("# measurement {} at t = {} s, cycle {}\n", name, info.time, info.cycle);
  // circle,x,y,radius,...,stress_xx,... (2D); sphere,x,y,z,radius,... (3D)
  std::string header = fmt::format("{},{},solid_fraction,porosity,particles,coordination",
                                   name.substr(0, name.size() - 1), ball_columns<dim>());
  for (const std::string& c : stress_columns<dim>()) header += ",stress_" + c;
  balls += header + ",mean_pressure\n";
  for (size_t k = 0; k < m.balls.size(); ++k) {
    const auto& r = m.ball_results[k];
    balls += fmt::format("{},{},{},{},{},{},{},{}\n", k, fmt::join(ball_geometry(m.balls[k]), ","), r.solid_fraction,
                         r.porosity, r.particles, r.coordination, fmt::join(stress_components(r.stress), ","),
                         r.mean_pressure);
  }
  io::write_file_atomically(dem_dir / "measurements.csv", balls);
  std::string regions = fmt::format("# region fill at t = {} s, cycle {}\n", info.time, info.cycle);
  regions += "region,area,solid_fraction,particles,empty_fraction\n";
  for (size_t k = 0; k < m.region_names.size(); ++k) {
    const auto& r = m.region_results[k];
    regions += fmt::format("{},{},{},{},{}\n", m.region_names[k], m.region_boxes[k].area(), r.solid_fraction,
                           r.particles, r.empty_fraction);
  }
  io::write_file_atomically(dem_dir / "regions.csv", regions);
}

std::filesystem::path frame_path(const std::filesystem::path& dem_dir, int index) {
  return dem_dir / "frames" / fmt::format("frame_{:06d}.h5", index);
}

template <int dim>
void write_frame_hdf5(const std::filesystem::path& dem_dir, const Study& study, const FrameInfo& info,
                      const Particles<dim>& p, const std::vector<ContactRecord<dim>>& contacts,
                      const FrameMeasurements<dim>& measured) {
  using Vec = typename Particles<dim>::Vec;
  using Spin = typename Particles<dim>::Spin;
  constexpr size_t d = dim, spin_components = components<Spin>();
  std::filesystem::create_directories(dem_dir / "frames");
  const std::vector<size_t> order = id_order(p);
  const size_t n = p.size(), m = contacts.size();
  std::vector<int64_t> ids(n);
  std::vector<double> position, velocity, spin, radius(n), mass(n);
  for (size_t k = 0; k < n; ++k) {
    const size_t i = order[k];
    ids[k] = p.id[i];
    append_flat(position, p.position[i]);
    append_flat(velocity, p.velocity[i]);
    append_flat(spin, p.spin[i]);
    radius[k] = p.radius[i];
    mass[k] = p.mass[i];
  }
  std::vector<int64_t> kind(m), id_i(m), id_j(m);
  std::vector<double> point, normal, normal_force(m), shear, branch, magnitude(m);
  std::unordered_map<int64_t, size_t> index_of;
  for (size_t i = 0; i < n; ++i) index_of[p.id[i]] = i;
  for (size_t c = 0; c < m; ++c) {
    const auto& r = contacts[c];
    kind[c] = r.wall ? 1 : 0;
    id_i[c] = r.id_i;
    id_j[c] = r.id_j_or_wall;
    append_flat(point, r.contact_point);
    append_flat(normal, r.normal);
    normal_force[c] = r.normal_force;
    append_flat(shear, r.shear_force);
    // Force chains: the branch from particle i's centre to the other centre (or the wall contact point).
    const Vec a = p.position[index_of.at(r.id_i)];
    const Vec b = branch_end(r, a, p, index_of);
    append_flat(branch, a);
    append_flat(branch, b);
    magnitude[c] = (r.normal_force * r.normal - r.shear_force).norm();
  }
  const size_t k = measured.balls.size(), q = measured.region_names.size();
  std::vector<double> ball_values, stress, geometry_values;
  std::vector<int64_t> ball_particles;
  for (size_t i = 0; i < k; ++i) {
    const auto& r = measured.ball_results[i];
    const auto g = ball_geometry(measured.balls[i]);
    geometry_values.insert(geometry_values.end(), g.begin(), g.end());
    ball_values.insert(ball_values.end(), {r.solid_fraction, r.porosity, r.coordination, r.mean_pressure});
    const auto s = stress_components(r.stress);
    stress.insert(stress.end(), s.begin(), s.end());
    ball_particles.push_back(r.particles);
  }
  std::vector<double> region_solid, region_empty, region_boxes;
  std::vector<int64_t> region_particles;
  std::string region_names;
  for (size_t i = 0; i < q; ++i) {
    region_solid.push_back(measured.region_results[i].solid_fraction);
    region_empty.push_back(measured.region_results[i].empty_fraction);
    region_particles.push_back(measured.region_results[i].particles);
    const auto& b = measured.region_boxes[i];
    region_boxes.insert(region_boxes.end(), {b.min.x(), b.min.y(), b.max.x(), b.max.y()});
    region_names += (i ? "," : "") + measured.region_names[i];
  }
  const std::string balls = ball_name<dim>();
  const size_t stress_count = stress_columns<dim>().size();
  io::write_hdf5_atomically(frame_path(dem_dir, info.index), [&](io::Hdf5File& f) {
    f.set_attribute("/", "format", std::string("diefill-dem-frame-1"));
    f.set_attribute("/", "study_name", study.name);
    f.set_attribute("/", "study_text", study.text);
    // Resolved: the outline's corners also where the study reads them from a drawing (the plots draw the die from it).
    f.set_attribute("/", "study_resolved", to_toml(study));
    f.set_attribute("/", "dimension", int64_t{dim});
    if constexpr (dim == 3) {
      f.set_attribute("/", "depth", study.die.depth);
      f.set_attribute("/", "front_back", std::string(study.die.periodic_depth ? "periodic" : "walls"));
    }
    f.set_attribute("/", "frame", int64_t{info.index});
    f.set_attribute("/", "time", info.time);
    f.set_attribute("/", "cycle", int64_t{info.cycle});
    f.set_attribute("/", "dt", info.dt);
    f.set_attribute("/", "kinetic_energy", info.kinetic_energy);
    f.set_attribute("/", "end_reason", info.end_reason);
    // The particles in the frame are those still in the die; what left is counted here.
    std::vector<int64_t> outflow_edge, outflow_count;
    std::vector<double> outflow_mass;
    for (const EdgeOutflow& e : info.outflow) {
      outflow_edge.push_back(e.edge);
      outflow_count.push_back(e.count);
      outflow_mass.push_back(e.mass);
    }
    f.set_attribute("/", "particles_departed", std::accumulate(outflow_count.begin(), outflow_count.end(), int64_t{0}));
    f.set_attribute("/", "mass_departed", std::accumulate(outflow_mass.begin(), outflow_mass.end(), 0.0));
    f.write("outflow/edge", outflow_edge);
    f.write("outflow/count", outflow_count);
    f.write("outflow/mass", outflow_mass);
    f.write("particles/id", ids);
    f.write("particles/position", position, {n, d});
    f.write("particles/velocity", velocity, {n, d});
    if constexpr (spin_components == 1) {
      f.write("particles/spin", spin);
    } else {
      f.write("particles/spin", spin, {n, spin_components});
    }
    f.write("particles/radius", radius);
    f.write("particles/mass", mass);
    f.write("contacts/kind", kind);
    f.write("contacts/id_i", id_i);
    f.write("contacts/id_j", id_j);
    f.write("contacts/point", point, {m, d});
    f.write("contacts/normal", normal, {m, d});
    f.write("contacts/normal_force", normal_force);
    f.write("contacts/shear_force", shear, {m, d});
    f.write("contacts/branch", branch, {m, 2 * d});
    f.write("contacts/force_magnitude", magnitude);
    f.write(balls + "/geometry", geometry_values, {k, d + 1});
    f.set_attribute(balls + "/geometry", "columns", std::string(ball_columns<dim>()));
    f.write(balls + "/values", ball_values, {k, 4});
    f.set_attribute(balls + "/values", "columns", std::string("solid_fraction,porosity,coordination,mean_pressure"));
    f.write(balls + "/stress", stress, {k, stress_count});
    f.set_attribute(balls + "/stress", "columns", fmt::format("{}", fmt::join(stress_columns<dim>(), ",")));
    f.write(balls + "/particles", ball_particles);
    f.write("regions/solid_fraction", region_solid);
    f.write("regions/empty_fraction", region_empty);
    f.write("regions/particles", region_particles);
    f.write("regions/box", region_boxes, {q, 4});
    f.set_attribute("regions/box", "columns", std::string("xmin,ymin,xmax,ymax"));
    f.set_attribute("regions", "names", region_names);
  });
}

template <int dim>
void write_frame_vtk(const std::filesystem::path& dem_dir, const FrameInfo& info, const Particles<dim>& p,
                     const std::vector<ContactRecord<dim>>& contacts, const std::vector<double>& frame_times) {
  using Vec = typename Particles<dim>::Vec;
  const std::filesystem::path dir = dem_dir / "vtk";
  std::filesystem::create_directories(dir);
  const auto force = contact_force_sums(p, contacts);

  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> radius, velocity, speed, force_magnitude;
  vtkNew<vtkIdTypeArray> ids;
  radius->SetName("radius");
  velocity->SetName("velocity");
  velocity->SetNumberOfComponents(3);
  speed->SetName("speed");
  force_magnitude->SetName("contact_force");
  ids->SetName("id");
  vtkNew<vtkCellArray> vertices;
  std::unordered_map<int64_t, size_t> index_of;
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3d x = as_3d(p.position[i]), v = as_3d(p.velocity[i]);
    const vtkIdType k = points->InsertNextPoint(x.x(), x.y(), x.z());
    index_of[p.id[i]] = i;
    vertices->InsertNextCell(1, &k);
    radius->InsertNextValue(p.radius[i]);
    velocity->InsertNextTuple3(v.x(), v.y(), v.z());
    speed->InsertNextValue(v.norm());
    force_magnitude->InsertNextValue(force[i].norm());
    ids->InsertNextValue(p.id[i]);
  }
  vtkNew<vtkPolyData> particles;
  particles->SetPoints(points);
  particles->SetVerts(vertices);
  particles->GetPointData()->AddArray(radius);
  particles->GetPointData()->AddArray(velocity);
  particles->GetPointData()->AddArray(speed);
  particles->GetPointData()->AddArray(force_magnitude);
  particles->GetPointData()->AddArray(ids);
  particles->GetPointData()->SetActiveScalars("radius");
  write_polydata(particles, dir / fmt::format("particles_{:06d}.vtp", info.index));

  // Force chains: a line per particle-particle contact between the two centres
  // (the branch vector), and from the centre to the contact point for walls.
  vtkNew<vtkPoints> chain_points;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkDoubleArray> normal_force;
  normal_force->SetName("normal_force");
  for (const auto& c : contacts) {
    const Vec a = p.position[index_of.at(c.id_i)];
    const Vec b = branch_end(c, a, p, index_of);
    const Eigen::Vector3d a3 = as_3d(a), b3 = as_3d(b);
    const vtkIdType line[2] = {chain_points->InsertNextPoint(a3.x(), a3.y(), a3.z()),
                               chain_points->InsertNextPoint(b3.x(), b3.y(), b3.z())};
    lines->InsertNextCell(2, line);
    normal_force->InsertNextValue(c.normal_force);
  }
  vtkNew<vtkPolyData> chains;
  chains->SetPoints(chain_points);
  chains->SetLines(lines);
  chains->GetCellData()->AddArray(normal_force);
  write_polydata(chains, dir / fmt::format("contacts_{:06d}.vtp", info.index));

  write_series(dir / "particles.pvd", "particles", frame_times);
  write_series(dir / "contacts.pvd", "contacts", frame_times);
}

#define DIEFILL_FRAME_INSTANCES(dim)                                                                              \
  template FrameMeasurements<dim> measure_frame<dim>(const Study&, const Particles<dim>&,                       \
                                                     const std::vector<ContactRecord<dim>>&);                    \
  template void write_frame_hdf5<dim>(const std::filesystem::path&, const Study&, const FrameInfo&,             \
                                      const Particles<dim>&, const std::vector<ContactRecord<dim>>&,             \
                                      const FrameMeasurements<dim>&);                                             \
  template void write_measurement_csvs<dim>(const std::filesystem::path&, const FrameInfo&,                     \
                                            const FrameMeasurements<dim>&);                                       \
  template void write_frame_vtk<dim>(const std::filesystem::path&, const FrameInfo&, const Particles<dim>&,     \
                                     const std::vector<ContactRecord<dim>>&, const std::vector<double>&);
DIEFILL_FRAME_INSTANCES(2)
DIEFILL_FRAME_INSTANCES(3)
#undef DIEFILL_FRAME_INSTANCES

}  // namespace diefill::dem
