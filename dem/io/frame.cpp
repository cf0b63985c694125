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
#include <vtkXMLPolyDataWriter.h>
#include <unistd.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "io/atomic_write.hpp"
#include "io/hdf5.hpp"

namespace diefill::dem {

namespace {

std::vector<size_t> id_order(const Particles<2>& p) {
  std::vector<size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p.id[a] < p.id[b]; });
  return order;
}

// Net contact force on each particle (memory order), for colouring.
std::vector<Eigen::Vector2d> contact_force_sums(const Particles<2>& p, const std::vector<ContactRecord<2>>& contacts) {
  std::unordered_map<int64_t, size_t> index_of;
  for (size_t i = 0; i < p.size(); ++i) index_of[p.id[i]] = i;
  std::vector<Eigen::Vector2d> sum(p.size(), Eigen::Vector2d::Zero());
  for (const auto& c : contacts) {
    // The normal points from i to the other body, so the normal force pushes i back.
    const Eigen::Vector2d on_i = -c.normal_force * c.normal + c.shear_force;
    sum[index_of.at(c.id_i)] += on_i;
    if (!c.wall) sum[index_of.at(c.id_j_or_wall)] -= on_i;
  }
  return sum;
}

void write_polydata(vtkPolyData* data, const std::filesystem::path& path) {
  const std::filesystem::path temporary = path.string() + ".tmp." + std::to_string(::getpid());
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(temporary.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  if (writer->Write() != 1) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error("cannot write " + path.string() + " (disk full or folder not writable?).");
  }
  std::filesystem::rename(temporary, path);
}

void write_series(const std::filesystem::path& path, const std::string& stem, const std::vector<double>& times) {
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (size_t k = 0; k < times.size(); ++k) {
    xml += fmt::format("  <DataSet timestep=\"{}\" file=\"{}_{:06d}.vtp\"/>\n", times[k], stem, k);
  }
  xml += "</Collection>\n</VTKFile>\n";
  io::write_file_atomically(path, xml);
}

}  // namespace

FrameMeasurements measure_frame(const Study& study, const Particles<2>& particles,
                                const std::vector<ContactRecord<2>>& contacts) {
  FrameMeasurements m;
  m.circles = study.measurement_circles();
  for (const Circle& c : m.circles) m.circle_results.push_back(measure_circle({c.centre, c.radius}, particles, contacts));
  for (const Region& r : study.die.regions) {
    m.region_names.push_back(r.name);
    m.region_boxes.push_back(r.box);
    m.region_results.push_back(measure_region(r.box, particles));
  }
  return m;
}

void write_measurement_csvs(const std::filesystem::path& dem_dir, const FrameInfo& info, const FrameMeasurements& m) {
  std::string circles = fmt::format("# measurement circles at t = {} s, cycle {}\n", info.time, info.cycle);
  circles += "circle,x,y,radius,solid_fraction,porosity,particles,coordination,stress_xx,stress_yy,stress_xy,mean_pressure\n";
  for (size_t k = 0; k < m.circles.size(); ++k) {
    const auto& c = m.circles[k];
    const auto& r = m.circle_results[k];
    circles += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", k, c.centre.x(), c.centre.y(), c.radius,
                           r.solid_fraction, r.porosity, r.particles, r.coordination, r.stress(0, 0), r.stress(1, 1),
                           r.stress(0, 1), r.mean_pressure);
  }
  io::write_file_atomically(dem_dir / "measurements.csv", circles);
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

void write_frame_hdf5(const std::filesystem::path& dem_dir, const Study& study, const FrameInfo& info,
                      const Particles<2>& p, const std::vector<ContactRecord<2>>& contacts,
                      const FrameMeasurements& measured) {
  std::filesystem::create_directories(dem_dir / "frames");
  const std::vector<size_t> order = id_order(p);
  const size_t n = p.size(), m = contacts.size();
  std::vector<int64_t> ids(n);
  std::vector<double> position(2 * n), velocity(2 * n), spin(n), radius(n), mass(n);
  for (size_t k = 0; k < n; ++k) {
    const size_t i = order[k];
    ids[k] = p.id[i];
    position[2 * k] = p.position[i].x();
    position[2 * k + 1] = p.position[i].y();
    velocity[2 * k] = p.velocity[i].x();
    velocity[2 * k + 1] = p.velocity[i].y();
    spin[k] = p.spin[i];
    radius[k] = p.radius[i];
    mass[k] = p.mass[i];
  }
  std::vector<int64_t> kind(m), id_i(m), id_j(m);
  std::vector<double> point(2 * m), normal(2 * m), normal_force(m), shear(2 * m), branch(4 * m), magnitude(m);
  std::unordered_map<int64_t, size_t> index_of;
  for (size_t i = 0; i < n; ++i) index_of[p.id[i]] = i;
  for (size_t c = 0; c < m; ++c) {
    const auto& r = contacts[c];
    kind[c] = r.wall ? 1 : 0;
    id_i[c] = r.id_i;
    id_j[c] = r.id_j_or_wall;
    point[2 * c] = r.contact_point.x();
    point[2 * c + 1] = r.contact_point.y();
    normal[2 * c] = r.normal.x();
    normal[2 * c + 1] = r.normal.y();
    normal_force[c] = r.normal_force;
    shear[2 * c] = r.shear_force.x();
    shear[2 * c + 1] = r.shear_force.y();
    // Force chains: the branch from particle i's centre to the other centre (or the wall contact point).
    const Eigen::Vector2d a = p.position[index_of.at(r.id_i)];
    const Eigen::Vector2d b = r.wall ? r.contact_point : p.position[index_of.at(r.id_j_or_wall)];
    branch[4 * c] = a.x();
    branch[4 * c + 1] = a.y();
    branch[4 * c + 2] = b.x();
    branch[4 * c + 3] = b.y();
    magnitude[c] = (r.normal_force * r.normal - r.shear_force).norm();
  }
  const size_t k = measured.circles.size(), q = measured.region_names.size();
  std::vector<double> circle_geometry, circle_values, stress;
  std::vector<int64_t> circle_particles;
  for (size_t i = 0; i < k; ++i) {
    const auto& c = measured.circles[i];
    const auto& r = measured.circle_results[i];
    circle_geometry.insert(circle_geometry.end(), {c.centre.x(), c.centre.y(), c.radius});
    circle_values.insert(circle_values.end(), {r.solid_fraction, r.porosity, r.coordination, r.mean_pressure});
    stress.insert(stress.end(), {r.stress(0, 0), r.stress(1, 1), r.stress(0, 1)});
    circle_particles.push_back(r.particles);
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
  io::write_hdf5_atomically(frame_path(dem_dir, info.index), [&](io::Hdf5File& f) {
    f.set_attribute("/", "format", std::string("diefill-dem-frame-1"));
    f.set_attribute("/", "study_name", study.name);
    f.set_attribute("/", "study_text", study.text);
    f.set_attribute("/", "dimension", int64_t{2});
    f.set_attribute("/", "frame", int64_t{info.index});
    f.set_attribute("/", "time", info.time);
    f.set_attribute("/", "cycle", int64_t{info.cycle});
    f.set_attribute("/", "dt", info.dt);
    f.set_attribute("/", "kinetic_energy", info.kinetic_energy);
    f.set_attribute("/", "end_reason", info.end_reason);
    f.write("particles/id", ids);
    f.write("particles/position", position, {n, 2});
    f.write("particles/velocity", velocity, {n, 2});
    f.write("particles/spin", spin);
    f.write("particles/radius", radius);
    f.write("particles/mass", mass);
    f.write("contacts/kind", kind);
    f.write("contacts/id_i", id_i);
    f.write("contacts/id_j", id_j);
    f.write("contacts/point", point, {m, 2});
    f.write("contacts/normal", normal, {m, 2});
    f.write("contacts/normal_force", normal_force);
    f.write("contacts/shear_force", shear, {m, 2});
    f.write("contacts/branch", branch, {m, 4});
    f.write("contacts/force_magnitude", magnitude);
    f.write("circles/geometry", circle_geometry, {k, 3});
    f.set_attribute("circles/geometry", "columns", std::string("x,y,radius"));
    f.write("circles/values", circle_values, {k, 4});
    f.set_attribute("circles/values", "columns", std::string("solid_fraction,porosity,coordination,mean_pressure"));
    f.write("circles/stress", stress, {k, 3});
    f.set_attribute("circles/stress", "columns", std::string("xx,yy,xy"));
    f.write("circles/particles", circle_particles);
    f.write("regions/solid_fraction", region_solid);
    f.write("regions/empty_fraction", region_empty);
    f.write("regions/particles", region_particles);
    f.write("regions/box", region_boxes, {q, 4});
    f.set_attribute("regions/box", "columns", std::string("xmin,ymin,xmax,ymax"));
    f.set_attribute("regions", "names", region_names);
  });
}

void write_frame_vtk(const std::filesystem::path& dem_dir, const FrameInfo& info, const Particles<2>& p,
                     const std::vector<ContactRecord<2>>& contacts, const std::vector<double>& frame_times) {
  const std::filesystem::path dir = dem_dir / "vtk";
  std::filesystem::create_directories(dir);
  const std::vector<Eigen::Vector2d> force = contact_force_sums(p, contacts);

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
  std::unordered_map<int64_t, vtkIdType> point_of;
  for (size_t i = 0; i < p.size(); ++i) {
    const vtkIdType k = points->InsertNextPoint(p.position[i].x(), p.position[i].y(), 0.0);
    point_of[p.id[i]] = k;
    vertices->InsertNextCell(1, &k);
    radius->InsertNextValue(p.radius[i]);
    velocity->InsertNextTuple3(p.velocity[i].x(), p.velocity[i].y(), 0.0);
    speed->InsertNextValue(p.velocity[i].norm());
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
    const Eigen::Vector2d a = p.position[static_cast<size_t>(point_of.at(c.id_i))];
    const Eigen::Vector2d b = c.wall ? c.contact_point : p.position[static_cast<size_t>(point_of.at(c.id_j_or_wall))];
    const vtkIdType line[2] = {chain_points->InsertNextPoint(a.x(), a.y(), 0.0),
                               chain_points->InsertNextPoint(b.x(), b.y(), 0.0)};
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

}  // namespace diefill::dem
