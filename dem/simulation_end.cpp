// End criteria: the equilibrium measures of a check and the run's end reason. Members of Simulation (simulation.hpp).
#include "dem/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace diefill::dem {

template <int dim>
void Simulation<dim>::measure_balance() {
  // Contact force magnitudes: over all contacts, and over the pairs alone (a
  // pair loads two particles, a wall contact one).
  double contact_sum = 0.0, pair_sum = 0.0;
  std::size_t contacts = 0;
  for (const auto& h : pair_histories_) {
    if (h.normal_force < 0.0) continue;
    const double magnitude = std::sqrt(h.normal_force * h.normal_force + h.shear.squaredNorm());
    contact_sum += magnitude;
    pair_sum += magnitude;
    ++contacts;
  }
  for (const auto& c : wall_contacts_) {
    if (c.normal_force < 0.0) continue;
    contact_sum += std::sqrt(c.normal_force * c.normal_force + c.shear.squaredNorm());
    ++contacts;
  }
  if (contacts == 0 || particles_.size() == 0) {  // no contacts yet: not at rest
    weight_held_since_ = -1.0;
    return;
  }
  double unbalanced_sum = 0.0, unbalanced_max = 0.0;
  Vec wall_reaction = Vec::Zero();  // the force the particles exert on all walls together
  for (std::size_t p = 0; p < particles_.size(); ++p) {  // fixed order: the same for any thread count
    unbalanced_sum += unbalanced_[p];
    unbalanced_max = std::max(unbalanced_max, unbalanced_[p]);
    wall_reaction -= wall_force_on_[p];
  }
  const double n = static_cast<double>(particles_.size());
  const double infinity = std::numeric_limits<double>::infinity();
  const double mean_contact = contact_sum / static_cast<double>(contacts);
  balance_.force_ratio = mean_contact > 0.0 ? (unbalanced_sum / n) / mean_contact : infinity;
  // PFC's maximum ratio (docs/dem.md, "Equilibrium"): the largest unbalanced force
  // over the mean applied force per particle, "the maximum unbalanced
  // mechanical force magnitude ... divided by the average applied mechanical
  // force magnitude" (Itasca, PFC 6.0, `zone ratio` and `model solve
  // ratio-maximum`). A ball's unbalanced force is the sum of its contact
  // forces and its weight (PFC's ball.force.unbal), so its applied force is
  // the sum of their magnitudes.
  const Vec weight = constants_.total_mass * settings_.gravity;
  const double mean_applied = (contact_sum + pair_sum + weight.norm()) / n;
  balance_.max_force_ratio = mean_applied > 0.0 ? unbalanced_max / mean_applied : infinity;
  balance_.kinetic_ratio = constants_.mean_mgr > 0.0 ? (kinetic_energy() / n) / constants_.mean_mgr : infinity;
  // At rest the walls carry the whole weight: every pair force cancels in the
  // sum over the particles, so what the walls do not carry accelerates the
  // bed as a whole (a bed still settling onto its floor, however slowly).
  // While a wall moves that need not be so, and the test is skipped.
  const bool walls_at_rest = std::all_of(walls_.begin(), walls_.end(),
                                         [](const Wall<dim>& w) { return !w.active || w.velocity.isZero(); });
  balance_.weight_tested = walls_at_rest && weight.norm() > 0.0;
  balance_.weight_ratio = weight.norm() > 0.0 ? (wall_reaction - weight).norm() / weight.norm() : 0.0;
  // The hold: since the first check of the present run of checks that passed.
  if (!balance_.weight_tested || !(balance_.weight_ratio < settings_.end.weight_ratio)) {
    weight_held_since_ = -1.0;
  } else if (weight_held_since_ < 0.0) {
    weight_held_since_ = time_;
  }
  balance_.weight_held = weight_held_since_ < 0.0 ? 0.0 : time_ - weight_held_since_;
  balance_.cycle = cycle_ - 1;
}

template <int dim>
void Simulation<dim>::reconsider_end() {
  end_reason_ = EndReason::running;
  const DemEnd& end = settings_.end;
  if (particles_.size() == 0 && !departures_.empty()) {
    end_reason_ = EndReason::emptied;  // nothing left to go on with
  } else if (end.cycles > 0 && cycle_ >= end.cycles) {
    end_reason_ = EndReason::cycles;
  } else if (end.time > 0.0 && time_ + 1e-6 * dt_ >= end.time) {
    end_reason_ = EndReason::time;
  }
}

template <int dim>
void Simulation<dim>::update_end_reason() {
  const DemEnd& end = settings_.end;
  const Balance& b = balance_;
  // Static by every measure of this cycle: the mean and the largest
  // unbalanced force, the motion, and the walls carrying the weight.
  const bool weight_carried =
      !b.weight_tested || (weight_held_since_ >= 0.0 && time_ - weight_held_since_ >= end.weight_window);
  const bool at_rest = b.cycle == cycle_ - 1 && b.force_ratio < end.force_ratio &&
                       b.max_force_ratio < end.max_force_ratio && b.kinetic_ratio < end.kinetic_ratio &&
                       weight_carried;
  // Not at rest while a wall set still has a motion, an appearance or a vanishing ahead.
  if (particles_.size() == 0 && !departures_.empty()) {
    end_reason_ = EndReason::emptied;
  } else if (end.equilibrium && time_ >= quiet_after_ && at_rest) {
    end_reason_ = EndReason::equilibrium;
  } else if (end.cycles > 0 && cycle_ >= end.cycles) {
    end_reason_ = EndReason::cycles;
  } else if (end.time > 0.0 && time_ + 1e-6 * dt_ >= end.time) {
    end_reason_ = EndReason::time;
  }
}

template void Simulation<2>::measure_balance();
template void Simulation<2>::reconsider_end();
template void Simulation<2>::update_end_reason();
template void Simulation<3>::measure_balance();
template void Simulation<3>::reconsider_end();
template void Simulation<3>::update_end_reason();

}  // namespace diefill::dem
