// Powder that leaves: a particle whose centre crosses an open edge is removed
// and its departure kept; one that passes a solid edge still stops the run. Mass is
// conserved to the particle, and a run restored mid-outflow goes on bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>
#include <string>

#include "dem/generation.hpp"
#include "dem_test_support.hpp"

namespace diefill::dem {
namespace {

using geometry::EdgeKind;
using test::Vec2;

TEST(Outflow, AParticleThroughAnOpenEdgeIsRemovedAtTheCycleItsCentreLeaves) {
  const auto outline = test::box_outline(0.1, 0.2);  // edge 2 (the top) is open
  auto s = test::plain_settings(1e8, 0.3, 1e-5);
  s.end.cycles = 1000;
  Simulation<2> sim(walls_from_outline(outline), test::one_disk({0.05, 0.19}, 0.005, Vec2(0.0, 5.0)), s, outline);
  const double mass = sim.particles().mass[0];
  // No gravity, no contact: y = 0.19 + 5 m/s * 1e-5 s * n reaches the top
  // (0.2) at n = 200; the boundary counts as inside, so the centre is out
  // after cycle 200 or 201 (rounding of the sum decides).
  EXPECT_EQ(sim.run(), EndReason::emptied);
  ASSERT_EQ(sim.particles().size(), 0u);
  ASSERT_EQ(sim.departures().size(), 1u);
  const Departure& d = sim.departures()[0];
  EXPECT_EQ(d.id, 0);
  EXPECT_EQ(d.edge, 2);
  EXPECT_TRUE(d.cycle == 200 || d.cycle == 201) << d.cycle;
  EXPECT_EQ(sim.cycle(), d.cycle);                       // the run ends with its last particle
  EXPECT_NEAR(d.time, d.cycle * 1e-5, 1e-16 * d.cycle);  // a sum of d.cycle steps of 1e-5 s
  EXPECT_EQ(d.mass, mass);
  EXPECT_EQ(d.radius, 0.005);
}

TEST(Outflow, AParticleThroughASolidEdgeStillStopsTheRun) {
  // The outline says the floor is a wall, but no DEM wall stands there (as
  // when the step is too large for the wall's stiffness): passing it is an error.
  const auto outline = test::box_outline(0.1, 0.2);
  auto s = test::plain_settings(1e8, 0.3, 1e-5);
  Simulation<2> sim({}, test::one_disk({0.05, 0.01}, 0.005, Vec2(0.0, -5.0)), s, outline);
  try {
    sim.run(1000);  // 10 mm to the floor at 5 mm/ms: out after 200 cycles
    FAIL() << "the particle passed the floor";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("particle 0 left the die at (0.05, -"), std::string::npos) << message;
    EXPECT_NE(message.find("through the wall edge 0 (it passed through a solid edge"), std::string::npos) << message;
  }
}

// A disk leaving a box past its top-right corner (the top, edge 2, open; the
// right side, edge 1, a wall with no DEM wall behind it, so nothing pushes):
// its step takes it across both edges' lines, and its end lies as near to
// one edge as to the other (the corner is nearest). The edge its path crosses
// first is the one it left by.
Simulation<2> disk_past_the_corner(Vec2 start, Vec2 velocity) {
  const auto outline = test::box_outline(0.1, 0.2);
  auto s = test::plain_settings(1e8, 0.3, 1e-5);
  s.end.cycles = 10;
  return Simulation<2>({}, test::one_disk(start, 0.005, velocity), s, outline);
}

TEST(Outflow, ALeavingParticleIsChargedToTheEdgeItsPathCrossedFirst) {
  // From 2 um left of the side and 1 um below the top at 1 m/s up and right:
  // over the step of 1e-5 s it crosses y = 0.2 at x = 0.1 - 1 um (on the top),
  // then x = 0.1 above the side's end (not on it), and ends 8 um right and 9 um
  // above the corner.
  Simulation<2> out_through_top = disk_past_the_corner({0.1 - 2e-6, 0.2 - 1e-6}, {1.0, 1.0});
  EXPECT_EQ(out_through_top.run(), EndReason::emptied);
  ASSERT_EQ(out_through_top.departures().size(), 1u);
  EXPECT_EQ(out_through_top.departures()[0].edge, 2);
  EXPECT_EQ(out_through_top.departures()[0].cycle, 1);
  EXPECT_NEAR(out_through_top.departures()[0].position.x(), 0.1 + 8e-6, 1e-15);
  EXPECT_EQ(out_through_top.departures()[0].velocity.y(), 1.0);
  // Mirrored: through the side first, then above it: a solid edge was passed.
  Simulation<2> out_through_side = disk_past_the_corner({0.1 - 1e-6, 0.2 - 2e-6}, {1.0, 1.0});
  try {
    out_through_side.run();
    FAIL() << "the disk passed the side wall";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("through the wall edge 1 (it passed through a solid edge"), std::string::npos)
        << e.what();
  }
}

TEST(Outflow, AParticleStartingOutsideIsRefusedSayingSo) {
  const auto outline = test::box_outline(0.1, 0.2);
  auto s = test::plain_settings(1e8, 0.3, 1e-5);
  for (const Vec2& outside : {Vec2(0.05, 0.25), Vec2(0.15, 0.1)}) {  // above the open top, beside a wall
    try {
      Simulation<2>(walls_from_outline(outline), test::one_disk(outside, 0.005), s, outline);
      FAIL() << "a particle outside the die was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("particle 0 starts outside the die"), std::string::npos) << e.what();
    }
  }
}

// 3D: the box extruded 0.03 m along z with front and back walls.
Simulation<3> sphere_in_a_3d_box(const Dimension<3>::Vec& x, const Dimension<3>::Vec& v, double wall_kn) {
  const auto outline = test::box_outline(0.1, 0.2);
  auto s = test::plain_settings<3>(1e8, 0.3, 1e-5);
  s.linear_laws().wall.normal.kn = wall_kn;
  s.linear_laws().wall.shear = {wall_kn, 0.3};
  s.end.cycles = 2000;
  Particles<3> p;
  p.add(0, x, 0.005, 7800.0, v);
  return Simulation<3>(walls_from_outline(outline, 0.03, true), p, s, outline);
}

TEST(Outflow, ASphereLeavesThroughTheOpenTopOfA3dDie) {
  Simulation<3> sim = sphere_in_a_3d_box({0.05, 0.19, 0.015}, {0.0, 5.0, 0.0}, 1e8);
  EXPECT_EQ(sim.run(), EndReason::emptied);
  ASSERT_EQ(sim.departures().size(), 1u);
  EXPECT_EQ(sim.departures()[0].edge, 2);
  EXPECT_TRUE(sim.departures()[0].cycle == 200 || sim.departures()[0].cycle == 201) << sim.departures()[0].cycle;
  EXPECT_EQ(sim.departures()[0].position.z(), 0.015);
}

TEST(Outflow, ASphereThroughTheFrontWallStopsTheRun) {
  // A front wall far too soft to stop it (1e-6 N/m): the centre passes z = 0.
  Simulation<3> sim = sphere_in_a_3d_box({0.05, 0.1, 0.01}, {0.0, 0.0, -5.0}, 1e-6);
  try {
    sim.run();
    FAIL() << "the sphere passed the front wall";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("particle 0 left the die through the front wall"), std::string::npos)
        << e.what();
  }
}

// 60 disks of 4-5 mm falling in a bin 0.1 m wide whose floor has an open slot
// 50 mm (5 to 6 diameters) wide in its middle, edge 1: they drain through it
// (a 30 mm slot arched over after 15 had left).
Simulation<2> draining_bin(long sort_interval = Simulation<2>::default_sort_interval) {
  const geometry::Outline outline(
      {{0.0, 0.0}, {0.025, 0.0}, {0.075, 0.0}, {0.1, 0.0}, {0.1, 0.2}, {0.0, 0.2}},
      {EdgeKind::wall, EdgeKind::atmosphere, EdgeKind::wall, EdgeKind::wall, EdgeKind::atmosphere, EdgeKind::wall});
  SimulationSettings<2> s = test::falling_disk_settings();
  Simulation<2> sim(walls_from_outline(outline),
                    generate_particles(outline, test::sixty_disks({{0.0, 0.02}, {0.1, 0.12}})), s, outline);
  sim.set_sort_interval(sort_interval);
  return sim;
}

// The count and the id set are the independent checks; each departure's mass is the
// particle's own, so the mass sum checks the bookkeeping, not the physics.
TEST(Outflow, InTheDiePlusLeftIsWhatWasGeneratedAtEveryCycle) {
  Simulation<2> sim = draining_bin();
  const Particles<2> generated = sim.particles();
  const double generated_mass = std::accumulate(generated.mass.begin(), generated.mass.end(), 0.0);
  std::size_t seen_leaving = 0;
  for (long n = 0; n < 30000 && sim.end_reason() == EndReason::running; ++n) {
    sim.step();
    // At every cycle: in the die + left = generated, particle by particle.
    if (sim.particles().size() + sim.departures().size() != generated.size()) {
      FAIL() << "at cycle " << sim.cycle() << ": " << sim.particles().size() << " in the die, "
             << sim.departures().size() << " left, " << generated.size() << " generated";
    }
    seen_leaving = sim.departures().size();
  }
  ASSERT_GT(seen_leaving, 20u);
  std::set<std::int64_t> ids(sim.particles().id.begin(), sim.particles().id.end());
  double left_mass = 0.0;
  for (const Departure& d : sim.departures()) {
    EXPECT_EQ(d.edge, 1) << "particle " << d.id << " left through edge " << d.edge;
    EXPECT_TRUE(ids.insert(d.id).second) << "particle " << d.id << " counted twice";
    const auto at = std::find(generated.id.begin(), generated.id.end(), d.id) - generated.id.begin();
    EXPECT_EQ(d.mass, generated.mass[static_cast<std::size_t>(at)]);
    left_mass += d.mass;
  }
  EXPECT_EQ(ids, std::set<std::int64_t>(generated.id.begin(), generated.id.end()));
  const double in_die = std::accumulate(sim.particles().mass.begin(), sim.particles().mass.end(), 0.0);
  // The same masses summed in another order: equal to rounding (60 terms, 1e-15 each).
  EXPECT_NEAR(in_die + left_mass, generated_mass, 1e-13 * generated_mass);
  // The rest carry on: departures in time order, every one after the last.
  EXPECT_TRUE(std::is_sorted(sim.departures().begin(), sim.departures().end(),
                             [](const Departure& a, const Departure& b) { return a.cycle < b.cycle; }));
}

TEST(Outflow, ARunRestoredMidOutflowGoesOnBitForBit) {
  for (long sort_interval : {0L, 250L}) {  // removal between sorts, and both in one run
    Simulation<2> straight = draining_bin(sort_interval), first = draining_bin(sort_interval);
    long cycles = 0;
    while (first.departures().size() < 5 && cycles < 40000) first.step(), ++cycles;
    ASSERT_GE(first.departures().size(), 5u) << "nothing drained";
    const SimulationState<2> saved = first.snapshot();
    for (long n = 0; n < cycles; ++n) straight.step();
    straight.snapshot();  // the uninterrupted run takes its checkpoint too (it forces a rebuild)
    Simulation<2> resumed = draining_bin(sort_interval);
    resumed.restore(saved);
    EXPECT_EQ(resumed.departures(), first.departures());
    for (long n = 0; n < 8000; ++n) {
      straight.step();
      resumed.step();
    }
    EXPECT_GT(straight.departures().size(), saved.departures.size()) << "nothing left after the restore";
    EXPECT_TRUE(straight.snapshot() == resumed.snapshot()) << "sort interval " << sort_interval;
  }
}

TEST(Outflow, RemovalDoesNotDependOnTheThreadCount) {
  Simulation<2> one = draining_bin(), two = draining_bin();
  two.set_threads(2);
  for (long n = 0; n < 8000; ++n) {
    one.step();
    two.step();
  }
  ASSERT_GT(one.departures().size(), 0u);
  EXPECT_TRUE(one.snapshot() == two.snapshot());
}

}  // namespace
}  // namespace diefill::dem
