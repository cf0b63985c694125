// Whole runs: a study's settling run conserves particles and keeps them
// inside; snapshot/restore resumes bit for bit; the end criteria. (Particles
// that leave: outflow_test.cpp.)
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "dem/generation.hpp"
#include "dem_test_support.hpp"
#include "geometry/study_file.hpp"

namespace diefill::dem {
namespace {

using test::Vec2;

Study ci_small() { return load_study(std::string(DIEFILL_STUDIES_DIR) + "/ci-small.toml"); }

TEST(Run, StudySettlingRunKeepsEveryParticleInside) {
  const Study study = ci_small();
  Simulation<2> sim(study);
  const std::size_t count = sim.particles().size();
  EXPECT_EQ(count, static_cast<std::size_t>(study.powder.particle_count()));
  // 500 fixed cycles of 1e-4 s, then adaptive (~2e-5 s): the bed lands and
  // packs, and may reach equilibrium within these cycles.
  sim.run(40000);
  EXPECT_TRUE(sim.end_reason() == EndReason::running || sim.end_reason() == EndReason::equilibrium);
  EXPECT_GT(sim.contact_count(), count);  // a bed, not a cloud
  ASSERT_EQ(sim.particles().size(), count);
  for (const Vec2& x : sim.particles().position) EXPECT_TRUE(study.die.outline.contains(x));
  // The adaptive step sits between the one-contact limit and a few contacts' limit.
  EXPECT_LT(sim.dt(), 0.8 * std::sqrt(Dimension<2>::mass(7800.0, 0.004) / 1e8));
  EXPECT_GT(sim.dt(), 1e-6);
}

using test::small_bed;

TEST(Run, SnapshotRestoreIsBitIdentical) {
  const long a = 2500, b = 2500;
  Simulation<2> straight = small_bed();
  Simulation<2> first = small_bed();
  for (long n = 0; n < a; ++n) first.step();
  const SimulationState<2> saved = first.snapshot();
  for (long n = 0; n < a; ++n) straight.step();
  straight.snapshot();  // the uninterrupted run also takes its checkpoint (it forces a rebuild)

  Simulation<2> resumed = small_bed();
  resumed.restore(saved);
  for (long n = 0; n < b; ++n) {
    straight.step();
    resumed.step();
  }
  ASSERT_GT(straight.contact_count(), 0u);
  EXPECT_TRUE(straight.particles() == resumed.particles());  // exact equality of every double
  EXPECT_EQ(straight.time(), resumed.time());
  EXPECT_EQ(straight.dt(), resumed.dt());
  EXPECT_TRUE(straight.snapshot() == resumed.snapshot());
}

TEST(Run, ACheckpointWithANonFiniteStateIsRefused) {
  Simulation<2> first = small_bed();
  for (long n = 0; n < 100; ++n) first.step();
  SimulationState<2> damaged = first.snapshot();
  damaged.particles.velocity[7].y() = std::numeric_limits<double>::quiet_NaN();
  Simulation<2> resumed = small_bed();
  try {
    resumed.restore(damaged);
    FAIL() << "a NaN velocity was restored";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    const std::string id = std::to_string(damaged.particles.id[7]);
    EXPECT_NE(message.find("particle " + id + " has a non-finite position, velocity or spin"), std::string::npos)
        << message;
  }
}

TEST(Run, SnapshotWithoutRestoreDoesNotChangeTheRun) {
  // Contact forces are summed in (i, j) order, so the forced rebuild leaves
  // the trajectory unchanged: a run with snapshots equals one without.
  Simulation<2> plain = small_bed(), checked = small_bed();
  for (long n = 0; n < 3000; ++n) {
    plain.step();
    checked.step();
    if (n % 700 == 0) checked.snapshot();
  }
  EXPECT_TRUE(plain.particles() == checked.particles());
}

TEST(Run, EndsOnCyclesTimeOrEquilibrium) {
  auto sim = small_bed();
  EXPECT_THROW(sim.run(), std::runtime_error);  // no end criterion: refused, not an endless loop
  SimulationSettings<2> s = sim.settings();
  s.end.cycles = 50;
  Simulation<2> by_cycles(sim.walls(), sim.particles(), s);
  EXPECT_EQ(by_cycles.run(), EndReason::cycles);
  EXPECT_EQ(by_cycles.cycle(), 50);
  s.end.cycles = 0;
  s.end.time = 0.01;
  Simulation<2> by_time(sim.walls(), sim.particles(), s);
  EXPECT_EQ(by_time.run(), EndReason::time);
  EXPECT_NEAR(by_time.time(), 0.01, 2e-5);  // within one step
  s.end.time = 5.0;
  s.end.equilibrium = true;
  Simulation<2> by_rest(sim.walls(), sim.particles(), s);
  EXPECT_EQ(by_rest.run(), EndReason::equilibrium);
  EXPECT_LT(by_rest.balance().force_ratio, s.end.force_ratio);
  EXPECT_LT(by_rest.balance().kinetic_ratio, s.end.kinetic_ratio);
  EXPECT_LT(by_rest.balance().max_force_ratio, s.end.max_force_ratio);
  EXPECT_LT(by_rest.balance().weight_ratio, s.end.weight_ratio);
  EXPECT_GE(by_rest.balance().weight_held, s.end.weight_window);
  EXPECT_LT(by_rest.time(), 5.0);
}

}  // namespace
}  // namespace diefill::dem
