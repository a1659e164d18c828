#include "sim/rcs/interpolator.hpp"

#include <cmath>

#include "sim/kinematics/forward_kinematics.hpp"
#include "sim/rcs/blend.hpp"
#include "sim/rcs/validate_motion.hpp"

namespace rds {

Interpolator::Interpolator(RobotModelPtr model, const PlannerSettings& settings, const VecX& q_start)
    : model_(std::move(model)), ik_(model_), settings_(settings), q_end_(q_start) {}

void Interpolator::emit(const PlannedMotion& m, int from, int to, long c0) {
  for (int k = from; k < to; ++k) release(m.samples()[k], c0 + k);
}

void Interpolator::release(const IpoSample& s, long cycle) {
  ready_.push_back(s);
  ready_.back().t = cycle * settings_.ipo_cycle;  // from whole cycles: no drift over long programs
  clock_ = cycle;
}

void Interpolator::hold(PlannedMotion m, int from, long c0) {
  const int earliest = std::max(from, m.cycles() - criterion_cycles(m, settings_));
  emit(m, from, earliest, c0);
  pending_ = std::move(m);
  pending_from_ = earliest;
  pending_c0_ = c0;
}

void Interpolator::flush_chain() {
  if (!chain_) return;
  chain_->close();
  IpoSample s;
  for (IpoStatus st = chain_->next(s, messages_, timing_); st == IpoStatus::Ok || st == IpoStatus::Final;
       st = chain_->next(s, messages_, timing_))
    release(s, chain_->cycle());
  clock_ = chain_->cycle();
  chain_.reset();
}

// The chain's open end flies by into a motion the chain cannot take (PTP, WAIT, ramp, #JOINT): the chain is
// closed and sampled to its end (as flush_chain does), its last motion's samples become a motion known by
// its samples and their path left, pending like any motion with fly-by, and
// add_planned superposes the next motion on it in joint space (blend.hpp: window, limits, messages).
void Interpolator::hand_over_chain() {
  chain_->close();
  const int last = chain_->last_index();
  const MotionSpec spec = chain_->last_spec();
  const double chain_length = chain_->last_length();
  std::vector<IpoSample> tail;
  std::vector<double> left;  // path left at each tail sample [m]
  long c_start = 0;
  IpoSample s;
  IpoStatus st = chain_->next(s, messages_, timing_);
  for (; st == IpoStatus::Ok || st == IpoStatus::Final; st = chain_->next(s, messages_, timing_)) {
    if (tail.empty() && s.motion != last) {
      release(s, chain_->cycle());
      continue;
    }
    if (tail.empty()) c_start = chain_->cycle();
    tail.push_back(s);
    left.push_back(chain_->path_left());
    if (st == IpoStatus::Final) break;
  }
  chain_.reset();
  if (tail.size() < 2 || st != IpoStatus::Final) {  // nothing to blend, or the chain stopped on a fault
    for (size_t k = 0; k < tail.size(); ++k) release(tail[k], c_start + static_cast<long>(k));
    return;
  }
  // Its sample 0 is its first in the chain (where its timing starts), not yet released: from 0 on.
  for (size_t k = 0; k < tail.size(); ++k) tail[k].t = static_cast<double>(k) * settings_.ipo_cycle;
  pending_ = PlannedMotion::from_samples(spec, last, std::move(tail), std::move(left), chain_length);
  pending_from_ = 0;
  pending_c0_ = c_start;
}

// A chain of one motion, not begun, whose fly-by the look-ahead cannot do well: that motion is planned
// whole and flies by the superposition way.
bool Interpolator::dissolve_chain() {
  const MotionSpec first = chain_->last_spec();
  const int first_index = chain_->last_index();
  q_end_ = chain_->q_start();
  chain_.reset();
  messages_.resize(chain_messages_);  // what the chain said of it (107, 103): planned anew, it says its own
  timing_.pop_back();
  --count_;
  return add_planned(first, first_index);
}

// A smooth LIN/CIRC (PTP) goes to the look-ahead chain of its space when one is open, or starts one (C_DIS;
// C_PTP), nothing pending.
bool Interpolator::add_to_chain(const MotionSpec& spec, int index, bool& taken) {
  taken = false;
  const bool joins = chain_ && !chain_->closed() && LookaheadChain::continues(spec, chain_->space());
  if (!joins && chain_ && chain_->dissolvable() && !dissolve_chain()) return false;
  if (!joins) {
    if (chain_ && !chain_->closed())
      hand_over_chain();
    else
      flush_chain();
    const auto space = LookaheadChain::starts(spec, settings_);
    if (pending_ || !space) return true;
    chain_.emplace(*model_, ik_, settings_, q_end_, clock_, *space);
    chain_messages_ = messages_.size();
  }
  switch (chain_->add(spec, index, messages_, timing_)) {
    case LookaheadChain::Added::Yes:
      taken = true;
      q_end_ = chain_->q_end();
      return true;
    case LookaheadChain::Added::Refused:
      if (!joins) chain_.reset();
      return false;
    case LookaheadChain::Added::NotHere:
      if (!joins)
        chain_.reset();
      else if (chain_->dissolvable())
        return dissolve_chain();
      else
        hand_over_chain();  // its last motion flies by into this one by superposition
      return true;
  }
  return true;
}

bool Interpolator::add(const MotionSpec& spec) {
  refused_ = true;  // until planned
  const int index = spec.id > 0 ? spec.id : count_ + 1;
  if (const auto bad = validate_motion(*model_, spec)) {
    messages_.push_back(
        {Severity::Error, RcsCode::InvalidRequest, motion_name(spec, index) + ": " + bad->text(), index});
    return false;
  }
  bool taken = false;
  if (!add_to_chain(spec, index, taken)) return false;
  if (taken) {
    ++count_;
    refused_ = false;
    return true;
  }
  refused_ = true;  // a dissolved chain's motion, planned anew, may have cleared it: this one is not yet
  return add_planned(spec, index);
}

bool Interpolator::add_planned(const MotionSpec& spec, int index) {
  const bool in_blend = spec.approx.any() || (pending_ && pending_->spec().approx.any());
  auto planned = PlannedMotion::plan(*model_, ik_, spec, index, q_end_, settings_, messages_, in_blend);
  if (!planned) return false;
  const long held = static_cast<long>(ready_.size()) + (pending_ ? pending_->cycles() : 0);
  if (held + planned->cycles() > settings_.max_queued_cycles) {
    messages_.push_back({Severity::Error, RcsCode::BudgetExceeded,
                         motion_name(spec, index) + ": " + std::to_string(planned->cycles()) +
                             " IPO cycles more would queue " + std::to_string(held + planned->cycles()) +
                             " ahead of the robot, over the budget of " +
                             std::to_string(settings_.max_queued_cycles) +
                             " (max_queued_cycles: settings/max_queued_cycles in a program, RCS data "
                             "max_queued_cycles in a session); send it once the robot has moved on",
                         index});
    return false;
  }
  const double ipo = settings_.ipo_cycle;
  long c0 = clock_;
  int from = 1;
  if (pending_) {
    const PlannedMotion& A = *pending_;
    const BlendWindow w = blend_window(A, *planned, settings_);
    int m = w.fits ? w.cycles : 0;
    BlendSamples blend;
    std::string why = w.why_not;
    while (m > 0) {
      blend = blend_samples(*model_, ik_, A, *planned, m, settings_);
      if (blend.fault.empty()) break;
      why = blend.fault;
      m = std::min(m - 1, m * 3 / 4);
    }
    const std::string name = motion_name(A.spec(), A.index());
    if (m < w.cycles || !w.fits) {
      if (settings_.strict) {
        messages_.push_back({Severity::Error, RcsCode::FlybyImpossibleStrict,
                             name + ": fly-by not possible: " + why, A.index()});
        return false;
      }
      if (m == 0)
        messages_.push_back({Severity::Warning, RcsCode::FlybyNotPossible,
                             name + ": fly-by not possible, exact stop instead: " + why, A.index()});
      else
        messages_.push_back({Severity::Warning, RcsCode::FlybyZoneReduced,
                             name + ": fly-by shortened from " + std::to_string(w.cycles) + " to " +
                                 std::to_string(m) + " IPO cycles: " + why,
                             A.index()});
    }
    const int k0 = A.cycles() - m;
    emit(A, pending_from_, k0, pending_c0_);
    for (int j = std::max(0, pending_from_ - k0); j <= m && m > 0; ++j)
      release(blend.samples[j], pending_c0_ + k0 + j);
    if (m == 0) emit(A, std::max(pending_from_, k0), A.cycles() + 1, pending_c0_);
    timing_.back().flyby = m > 0;
    c0 = pending_c0_ + k0;
    from = m + 1;
    pending_.reset();
  }
  ++count_;
  refused_ = false;
  q_end_ = planned->q_end();
  timing_.push_back({index, c0 * ipo, (c0 + planned->cycles()) * ipo, false});
  if (spec.approx.any())
    hold(std::move(*planned), from, c0);
  else
    emit(*planned, from, planned->cycles() + 1, c0);
  return true;
}

void Interpolator::finish() {
  if (chain_ && !chain_->closed()) {
    if (!refused_)
      messages_.push_back({Severity::Warning, RcsCode::FlybyNoNextMotion,
                           chain_->last_name() + ": fly-by programmed but no motion follows: exact stop",
                           chain_->last_index()});
    chain_->close();
  }
  if (!pending_) return;
  const PlannedMotion& A = *pending_;
  if (!refused_)  // after a refused motion its error already says why the program stops here
    messages_.push_back(
        {Severity::Warning, RcsCode::FlybyNoNextMotion,
         motion_name(A.spec(), A.index()) + ": fly-by programmed but no motion follows: exact stop",
         A.index()});
  emit(A, pending_from_, A.cycles() + 1, pending_c0_);
  pending_.reset();
}

IpoStatus Interpolator::next(IpoSample& out) {
  if (ready_.empty() && chain_) {
    IpoSample s;
    const IpoStatus st = chain_->next(s, messages_, timing_);
    if (st == IpoStatus::NeedMoreData) return st;
    if (st == IpoStatus::Ok || st == IpoStatus::Final) release(s, chain_->cycle());
    if (chain_->done()) chain_.reset();
  }
  if (ready_.empty()) return pending_ ? IpoStatus::NeedMoreData : IpoStatus::Idle;
  out = std::move(ready_.front());
  ready_.pop_front();
  return ready_.empty() && !pending_ && !chain_ ? IpoStatus::Final : IpoStatus::Ok;
}

PlanResult plan_program(const RobotModelPtr& model, const Program& program) {
  PlanResult r;
  Interpolator ip(model, program.settings, program.q_start);
  const int n = model->nq;
  r.samples.push_back(
      {0.0, program.q_start, VecX::Zero(n), VecX::Zero(n), tcp_in_world(*model, program.q_start), 0});
  auto drain = [&] {
    IpoSample s;
    for (IpoStatus st = ip.next(s); st == IpoStatus::Ok || st == IpoStatus::Final; st = ip.next(s))
      r.samples.push_back(std::move(s));
  };
  r.ok = true;
  std::optional<RcsMessage> over;  // the plan keeps every sample: the queue budget bounds the whole program
  for (const MotionSpec& m : program.motions) {
    if (!ip.add(m)) {
      r.ok = false;
      break;
    }
    drain();
    if (static_cast<long>(r.samples.size()) > program.settings.max_queued_cycles) {
      over = RcsMessage{Severity::Error, RcsCode::BudgetExceeded,
                        motion_name(m, ip.motions_added()) + ": the plan holds " +
                            std::to_string(r.samples.size()) + " IPO samples, over the budget of " +
                            std::to_string(program.settings.max_queued_cycles) +
                            " for a whole program (settings/max_queued_cycles)",
                        ip.motions_added()};
      r.ok = false;
      break;
    }
  }
  ip.finish();
  drain();
  r.timing = ip.timing();
  r.messages = ip.messages();
  if (over) r.messages.push_back(*over);
  return r;
}

}  // namespace rds
