// Unit checks of the linear contact law: force at a known overlap, the
// incremental shear spring, the Coulomb cap, the dashpot, and the table.
#include <gtest/gtest.h>

#include "dem/contact_law.hpp"
#include "dem/contact_models.hpp"

namespace diefill::dem {
namespace {

using Vec2 = Dimension<2>::Vec;

ContactLaw linear(double kn, double ks, double mu, double zeta = 0.0) {
  ContactLaw law;
  law.normal.kn = kn;
  law.shear = {ks, mu};
  law.dashpot.damping_ratio = zeta;
  return law;
}

ContactState<2> state(double overlap, Vec2 normal, Vec2 velocity, Vec2 shear = Vec2::Zero()) {
  return {overlap, normal, velocity, 1.0, 1e-5, shear};  // m* = 1 kg: sqrt(m*) = 1
}

TEST(ContactLaw, NormalForceIsStiffnessTimesOverlap) {
  const auto f = evaluate(linear(1e8, 1e8, 0.3), state(1e-6, {1, 0}, {0, 0}));
  EXPECT_DOUBLE_EQ(f.normal_force, 100.0);  // one product: exact to the last bits
  EXPECT_EQ(f.shear_force, Vec2::Zero());
}

TEST(ContactLaw, ShearSpringAccumulatesOpposingTheSlidingVelocity) {
  // i slides at +0.01 m/s along y relative to the other body: dF = -ks v dt.
  const auto f = evaluate(linear(1e8, 1e8, 1.0), state(1e-6, {1, 0}, {0.0, 0.01}, {0.0, -3.0}));
  EXPECT_NEAR(f.shear_force.y(), -3.0 - 1e8 * 0.01 * 1e-5, 1e-12);  // round-off of a few operations
  EXPECT_NEAR(f.shear_force.x(), 0.0, 1e-15);
}

TEST(ContactLaw, ShearIsCappedAtFrictionTimesNormal) {
  const auto f = evaluate(linear(1e8, 1e8, 0.3), state(1e-6, {1, 0}, {0.0, 10.0}));
  EXPECT_NEAR(f.shear_force.norm(), 0.3 * 100.0, 1e-12);  // the cap rescales exactly up to round-off
}

TEST(ContactLaw, StoredShearTurnsIntoTheNewTangentPlane) {
  // A stored shear with a normal component loses that component.
  const auto f = evaluate(linear(1e8, 1e8, 1.0), state(1e-6, {0, 1}, {0, 0}, {2.0, 0.5}));
  EXPECT_NEAR(f.shear_force.y(), 0.0, 1e-15);
  EXPECT_NEAR(f.shear_force.x(), 2.0, 1e-15);
}

TEST(ContactLaw, DashpotAddsDampingAndNeverPulls) {
  const double zeta = 0.2;
  const auto law = linear(1e8, 1e8, 0.3, zeta);
  const double c = 2.0 * zeta * std::sqrt(1e8 * 1.0);
  const auto approaching = evaluate(law, state(1e-6, {1, 0}, {0.5, 0}));
  EXPECT_NEAR(approaching.normal_force, 100.0 + c * 0.5, 1e-9);  // a few operations' round-off
  const auto separating = evaluate(law, state(1e-6, {1, 0}, {-5.0, 0}));
  EXPECT_EQ(separating.normal_force, 0.0);  // clamped: no attraction
}

TEST(ContactModels, TableMapsEveryDampingKeyword) {
  Damping local{DampingModel::local, 0.7, 0.5};
  EXPECT_EQ(keyword(DampingModel::local), "local");
  EXPECT_EQ(damping_model(DampingModel::local).local_damping(local), 0.7);
  EXPECT_EQ(damping_model(DampingModel::local).contact_damping_ratio(local), 0.0);
  Damping viscous{DampingModel::viscous, 0.7, 0.5};
  EXPECT_EQ(keyword(DampingModel::viscous), "viscous");
  EXPECT_EQ(damping_model(DampingModel::viscous).local_damping(viscous), 0.0);
  // The chosen zeta gives back e = 0.5 in the zero-force convention; it lies
  // above the textbook zero-overlap zeta 0.2154 (the peers' README), which
  // damps too little and rebounds at 0.55.
  const double zeta = damping_model(DampingModel::viscous).contact_damping_ratio(viscous);
  EXPECT_NEAR(restitution_of_damping_ratio(zeta), 0.5, 1e-9);
  EXPECT_GT(zeta, 0.2154);
}

}  // namespace
}  // namespace diefill::dem
