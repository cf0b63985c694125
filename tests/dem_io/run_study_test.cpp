// Shows that a whole DEM run of the CI study keeps every particle inside the
// die and none lost in every frame, writes complete frames and a summary, and
// that a run interrupted by SIGINT resumes to the uninterrupted final state
// bit for bit.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include "dem/io/checkpoint.hpp"
#include "dem/io/frame.hpp"
#include "dem/io/run.hpp"
#include "geometry/study_file.hpp"
#include "io/hdf5.hpp"

#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkIntArray.h>
#include <vtkCell.h>

namespace diefill::dem {
namespace {

namespace fs = std::filesystem;

std::string fmt_frame(const std::string& stem, int index) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%06d.vtp", stem.c_str(), index);
  return name;
}

// The tests' folder under /tmp goes when the test program ends.
const struct RemoveAtExit {
  ~RemoveAtExit() { fs::remove_all(fs::temp_directory_path() / ("diefill_run_" + std::to_string(::getpid()))); }
} remove_at_exit;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("diefill_run_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

Study ci_study(const std::vector<Override>& overrides = {}) {
  return load_study(std::string(DIEFILL_SOURCE_DIR) + "/studies/ci-small.toml", overrides);
}

TEST(RunStudy, EveryFrameKeepsAllParticlesInsideTheDie) {
  const Study study = ci_study({Override::parse("dem.end.time=1.0"), Override::parse("dem.output.vtk=true")});
  const fs::path dir = fresh_dir("frames");
  const RunSummary summary = run_study(study, {dir, false, true});
  const int n = study.powder.particle_count();
  EXPECT_EQ(summary.particles, static_cast<size_t>(n));
  ASSERT_GE(summary.frames, 2);
  std::vector<int64_t> first_ids;
  for (int k = 0; k < summary.frames; ++k) {
    const io::Hdf5File f = io::Hdf5File::open_read(frame_path(dir, k));
    const auto ids = f.read_integers("particles/id");
    const auto position = f.read_doubles("particles/position");
    ASSERT_EQ(ids.size(), static_cast<size_t>(n)) << "frame " << k << " lost particles";
    if (k == 0) first_ids = ids;
    EXPECT_EQ(ids, first_ids) << "frame " << k << " has other particles than frame 0";
    for (size_t i = 0; i < ids.size(); ++i) {
      const Vec2 x(position[2 * i], position[2 * i + 1]);
      ASSERT_TRUE(x.allFinite());
      ASSERT_TRUE(study.die.outline.contains(x)) << "particle " << ids[i] << " outside the die in frame " << k;
    }
    EXPECT_EQ(f.string_attribute("/", "study_text"), study.text);  // provenance
  }
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "measurements.csv"));
  EXPECT_TRUE(fs::exists(dir / "regions.csv"));
  // Every frame carries the measurements: one row per circle and per region.
  const io::Hdf5File last = io::Hdf5File::open_read(frame_path(dir, summary.frames - 1));
  std::vector<hsize_t> shape;
  last.read_doubles("circles/values", &shape);
  EXPECT_EQ(shape[0], study.measurement_circles().size());
  EXPECT_EQ(last.read_doubles("regions/solid_fraction").size(), study.die.regions.size());
  // The history holds every 25th particle, sampled every 100 cycles from cycle 0.
  const io::Hdf5File history = io::Hdf5File::open_read(dir / "history.h5");
  EXPECT_EQ(history.read_integers("id").size(), study.history_ids().size());
  const auto cycles = history.read_integers("cycle");
  ASSERT_FALSE(cycles.empty());
  EXPECT_EQ(cycles.front(), 0);
  EXPECT_EQ(cycles.size(), static_cast<size_t>(summary.cycles / 100 + 1));
  EXPECT_TRUE(fs::exists(dir / "vtk" / "particles.pvd"));
  // ParaView's reader (VTK) opens the last frame and finds every particle and its fields.
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((dir / "vtk" / fmt_frame("particles", summary.frames - 1)).c_str());
  reader->Update();
  ASSERT_NE(reader->GetOutput(), nullptr);
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), n);
  for (const char* field : {"radius", "velocity", "speed", "contact_force", "id"}) {
    EXPECT_NE(reader->GetOutput()->GetPointData()->GetArray(field), nullptr) << field;
  }
  vtkNew<vtkXMLPolyDataReader> chains;
  chains->SetFileName((dir / "vtk" / fmt_frame("contacts", summary.frames - 1)).c_str());
  chains->Update();
  EXPECT_GT(chains->GetOutput()->GetNumberOfLines(), n / 2);  // a settled bed is full of contacts
  EXPECT_NE(chains->GetOutput()->GetCellData()->GetArray("normal_force"), nullptr);
  EXPECT_TRUE(fs::exists(dir / "checkpoint.h5"));
}

TEST(RunStudy, ParticlesThatLeaveAreCountedInEveryFrameAndEndTheirHistories) {
  // The left wall (edge 10) open: the powder falling past it leaves the die.
  const Study study = ci_study({Override::parse("die.open_edges=[9, 10]"), Override::parse("dem.end.time=0.3")});
  const fs::path dir = fresh_dir("outflow");
  const RunSummary summary = run_study(study, {dir, false, true});
  const auto n = static_cast<std::size_t>(study.powder.particle_count());
  ASSERT_GT(summary.departed, 0u);
  EXPECT_EQ(summary.particles + summary.departed, n);
  int64_t departed_before = 0;
  for (int k = 0; k < summary.frames; ++k) {
    const io::Hdf5File f = io::Hdf5File::open_read(frame_path(dir, k));
    const auto ids = f.read_integers("particles/id");
    const int64_t departed = f.integer_attribute("/", "particles_departed");
    EXPECT_EQ(ids.size() + static_cast<std::size_t>(departed), n) << "frame " << k;
    EXPECT_GE(departed, departed_before) << "frame " << k << ": a particle came back";
    departed_before = departed;
    const auto edges = f.read_integers("outflow/edge"), counts = f.read_integers("outflow/count");
    ASSERT_EQ(edges, (std::vector<int64_t>{9, 10}));  // the open edges, in edge order
    EXPECT_EQ(counts[0] + counts[1], departed);
  }
  EXPECT_EQ(departed_before, static_cast<int64_t>(summary.departed));
  // The history's samples of a particle that left are NaN from the first sample after it left.
  const Checkpoint<2> book = read_checkpoint<2>(dir);
  ASSERT_EQ(book.state.departures.size(), summary.departed);
  const io::Hdf5File history = io::Hdf5File::open_read(dir / "history.h5");
  const auto ids = history.read_integers("id");
  const auto cycles = history.read_integers("cycle");
  const auto position = history.read_doubles("position");
  int ended = 0;
  for (const Departure& d : book.state.departures) {
    const auto at = std::find(ids.begin(), ids.end(), d.id);
    if (at == ids.end()) continue;
    const auto column = static_cast<std::size_t>(at - ids.begin());
    ++ended;
    for (std::size_t s = 0; s < cycles.size(); ++s) {
      const double x = position[(s * ids.size() + column) * 2];
      EXPECT_EQ(std::isnan(x), cycles[s] >= d.cycle) << "particle " << d.id << " at cycle " << cycles[s];
    }
  }
  EXPECT_GT(ended, 0) << "no tracked particle left: the history's NaN samples are untested";
}

// The wall cells of walls_NNNNNN.vtp with set `set`: their points' x, in file order.
std::vector<double> wall_points_x(const fs::path& file, int set, int* cells = nullptr) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkPolyData* data = reader->GetOutput();
  auto* sets = vtkIntArray::SafeDownCast(data->GetCellData()->GetArray("set"));
  std::vector<double> xs;
  int count = 0;
  for (vtkIdType c = 0; sets && c < data->GetNumberOfCells(); ++c) {
    if (sets->GetValue(c) != set) continue;
    ++count;
    vtkCell* cell = data->GetCell(c);
    for (vtkIdType k = 0; k < cell->GetNumberOfPoints(); ++k) xs.push_back(data->GetPoint(cell->GetPointId(k))[0]);
  }
  if (cells) *cells = count;
  return xs;
}

TEST(RunStudy, WallFilesShowEachWallSetWhereItIsInEachFrame) {
  // The feed shoe (set 1) passes at 0.1 m/s from t = 0.15 s; the die (set 0) stays.
  const Study study = load_study(std::string(DIEFILL_SOURCE_DIR) + "/studies/feed-shoe.toml",
                                 {Override::parse("dem.end.time=0.3"), Override::parse("dem.output.vtk=true"),
                                  Override::parse("dem.output.frame_interval=0.1")});
  const fs::path dir = fresh_dir("walls");
  const RunSummary summary = run_study(study, {dir, false, true});
  ASSERT_EQ(summary.frames, 4);
  EXPECT_TRUE(fs::exists(dir / "vtk" / "walls.pvd"));
  const fs::path first = dir / "vtk" / fmt_frame("walls", 0), last = dir / "vtk" / fmt_frame("walls", 3);
  const double t_last = io::Hdf5File::open_read(frame_path(dir, 3)).double_attribute("/", "time");
  int shoe_cells = 0, die_cells = 0, open_cells = 0;
  const auto shoe_before = wall_points_x(first, 1, &shoe_cells), shoe_after = wall_points_x(last, 1);
  const auto die_before = wall_points_x(first, 0, &die_cells), die_after = wall_points_x(last, 0);
  wall_points_x(last, -1, &open_cells);
  EXPECT_EQ(shoe_cells, 3);  // a box open at the bottom
  EXPECT_EQ(die_cells + open_cells, static_cast<int>(study.die.outline.edges().size()));
  ASSERT_EQ(shoe_before.size(), shoe_after.size());
  for (std::size_t k = 0; k < shoe_before.size(); ++k) {
    // Points are single precision in the file: 1e-6 m at these coordinates.
    EXPECT_NEAR(shoe_after[k] - shoe_before[k], 0.1 * (t_last - 0.15), 1e-6) << "point " << k;
  }
  EXPECT_EQ(die_before, die_after);
}

std::vector<double> final_positions(const fs::path& dir, int frames) {
  return io::Hdf5File::open_read(frame_path(dir, frames - 1)).read_doubles("particles/position");
}

TEST(RunStudy, InterruptedRunResumesBitForBit) {
  const Study study = ci_study({Override::parse("dem.end.time=0.5"), Override::parse("dem.output.vtk=false"),
                                Override::parse("dem.output.checkpoint_interval=0.05")});
  const fs::path whole = fresh_dir("whole"), parts = fresh_dir("parts");
  const RunSummary uninterrupted = run_study(study, {whole, false, true});

  // SIGINT a little into the run: it writes a checkpoint and returns.
  std::thread interrupter([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(80));
    std::raise(SIGINT);
  });
  const RunSummary first = run_study(study, {parts, false, true});
  interrupter.join();
  if (!first.interrupted) GTEST_SKIP() << "the run finished before the interrupt arrived";
  EXPECT_LT(first.cycles, uninterrupted.cycles);
  const RunSummary resumed = run_study(study, {parts, true, true});
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(resumed.cycles, uninterrupted.cycles);
  EXPECT_EQ(resumed.frames, uninterrupted.frames);
  EXPECT_EQ(resumed.time, uninterrupted.time);  // bit for bit, not within a tolerance
  EXPECT_EQ(final_positions(parts, resumed.frames), final_positions(whole, uninterrupted.frames));
  // Histories too: the samples after the checkpoint were dropped and taken again.
  const auto history_whole = io::Hdf5File::open_read(whole / "history.h5");
  const auto history_parts = io::Hdf5File::open_read(parts / "history.h5");
  EXPECT_EQ(history_whole.read_integers("cycle"), history_parts.read_integers("cycle"));
  EXPECT_EQ(history_whole.read_doubles("velocity"), history_parts.read_doubles("velocity"));
  EXPECT_EQ(history_whole.read_doubles("force"), history_parts.read_doubles("force"));
  for (int k = 0; k < uninterrupted.frames; ++k) {
    const auto a = io::Hdf5File::open_read(frame_path(whole, k)).read_doubles("particles/velocity");
    const auto b = io::Hdf5File::open_read(frame_path(parts, k)).read_doubles("particles/velocity");
    EXPECT_EQ(a, b) << "frame " << k << " differs";
  }
}

TEST(RunStudy, WallClockCheckpointsLeaveTheRunUnchanged) {
  // Checkpoints every few milliseconds of run time (none by simulated time) give the
  // same final state as a run with only its final checkpoint.
  const auto base = std::vector<Override>{Override::parse("dem.end.time=0.4"), Override::parse("dem.output.vtk=false"),
                                          Override::parse("dem.output.checkpoint_interval=1000")};
  auto often = base;
  often.push_back(Override::parse("dem.output.checkpoint_wall_seconds=0.005"));
  const fs::path a = fresh_dir("wall_rare"), b = fresh_dir("wall_often");
  const RunSummary rare = run_study(ci_study(base), {a, false, true});
  const RunSummary frequent = run_study(ci_study(often), {b, false, true});
  EXPECT_TRUE(fs::exists(b / "checkpoint.previous.h5"));  // more than the final checkpoint was written
  EXPECT_EQ(frequent.cycles, rare.cycles);
  EXPECT_EQ(final_positions(b, frequent.frames), final_positions(a, rare.frames));
}

TEST(RunStudy, ResumingAFinishedRunAddsNothing) {
  // A kill that lands after the last frame but a resume anyway (the kill test can do that).
  const Study study = ci_study({Override::parse("dem.end.time=0.3"), Override::parse("dem.output.vtk=false")});
  const fs::path dir = fresh_dir("finished");
  const RunSummary done = run_study(study, {dir, false, true});
  const RunSummary again = run_study(study, {dir, true, true});
  EXPECT_EQ(again.frames, done.frames);
  EXPECT_EQ(again.cycles, done.cycles);
  EXPECT_FALSE(fs::exists(frame_path(dir, done.frames)));  // no duplicate final frame
}

TEST(RunStudy, ResumeRefusesAnotherStudyAndMissingCheckpoints) {
  const fs::path dir = fresh_dir("refuse");
  EXPECT_THROW(run_study(ci_study(), {dir, true, true}), std::runtime_error);  // nothing to resume
  run_study(ci_study({Override::parse("dem.end.cycles=200")}), {dir, false, true});
  try {
    // Another powder: a run no uninterrupted one could give. Refused, naming the key.
    run_study(ci_study({Override::parse("dem.end.cycles=200"), Override::parse("powder.friction=0.3")}), {dir, true, true});
    FAIL() << "resumed a checkpoint of another study";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("powder.friction: 0.1 in the checkpoint, 0.3 now"), std::string::npos) << e.what();
  }
  // Another end limit leaves the run so far as it was: it goes on to the new one.
  const RunSummary longer = run_study(ci_study({Override::parse("dem.end.cycles=300")}), {dir, true, true});
  EXPECT_EQ(longer.cycles, 300);
}

TEST(RunStudy, UnwritableOutputFolderIsReported) {
  // Tests run as root, who writes anywhere; a folder under a regular file cannot be made by anyone.
  const fs::path file = fresh_dir("blocker");
  fs::create_directories(file.parent_path());
  { std::ofstream(file) << "a file, not a folder"; }
  try {
    run_study(ci_study(), {file / "dem", false, true});
    FAIL() << "no error for an output folder under a file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((file / "dem").string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace diefill::dem
