#pragma once
// Core fuzzing of the estimators that learn the plant: recursive least squares and the drive
// identifier (identification.hpp), the braking learner and the terminal correction
// (adaptation.hpp). Part of core_harness.hpp (included there after its Reader, Report and Motion;
// not a header of its own). Invariants, after a configure() that returned Ok:
//   - estimates and uncertainties are finite and the estimates inside their plausibility band;
//   - a non-finite (or flagged) input is rejected with its documented status and changes nothing;
//   - no lock-out: a twin fed only the plausible samples accepts them (at most a few rejected
//     as non-finite in a row), and so must the estimator under test after hostile samples
//     (unless an accepted absurd sample moved the estimate itself beyond 1e15: with no band and
//     no gate, y = −3e38 is trusted, and then φᵀx overflows for every later sample in float).

namespace predstop::fuzz {

//! Consecutive plausible samples an estimator may still reject as non-finite after hostile ones
//! while its twin (which never saw them) accepts them.
inline constexpr int kMaxLockedOut = 8;
//! An estimate beyond this (the plausible ones are O(1)) was put there by accepted absurd samples.
inline constexpr double kAbsurdEstimate = 1e15;

//! Bit for bit the same fixed-size Eigen matrix (an unchanged state, not just an equal one).
template <class M>
bool same(const M& a, const M& b) {
  return std::memcmp(a.data(), b.data(), sizeof(typename M::Scalar) * std::size_t(a.size())) == 0;
}

//! Estimate inside [lower, upper], covariance finite with a non-negative diagonal (a prior σ
//! whose square underflows gives 0) and its trace within the bound (rounding allowed).
template <class S, int N>
void check_rls_state(Report& rep, const RecursiveLeastSquares<S, N>& rls,
                     const RlsParams<S, N>& p, int k) {
  const auto& x = rls.estimate();
  const auto& P = rls.covariance();
  rep.check(x.allFinite(), "RLS estimate not finite", k);
  rep.check(P.allFinite(), "RLS covariance not finite", k);
  for (int i = 0; i < N; ++i) {
    rep.check(x(i) >= p.lower(i) && x(i) <= p.upper(i), "RLS estimate outside its band", k);
    rep.check(P(i, i) >= S(0), "RLS covariance diagonal negative", k);
    rep.check(finite(rls.std_dev(i)), "RLS std_dev not finite", k);
  }
  rep.check(double(P.trace()) <= double(p.max_covariance_trace) *
                                     (1 + 8 * N * double(std::numeric_limits<S>::epsilon())),
            "RLS covariance trace above its bound", k);
  rep.check(finite(rls.last_innovation()), "RLS innovation not finite", k);
}

template <class S, int N>
void run_rls_n(Report& rep, Reader& r) {
  using Rls = RecursiveLeastSquares<S, N>;
  using Vector = typename Rls::Vector;
  RlsParams<S, N> p;
  const bool banded = r.chance(200);
  for (int i = 0; i < N; ++i) {
    p.prior(i) = r.around<S>(0.5);
    p.prior_std(i) = r.around<S>(1);
    if (banded) {
      p.lower(i) = r.around<S>(-10);
      p.upper(i) = r.around<S>(10);
    }
  }
  p.forgetting = r.chance(80) ? S(1) : r.around<S>(0.99);
  p.noise_std = r.around<S>(0.1);
  p.max_covariance_trace = r.around<S>(1e6);
  p.outlier_gate = r.chance(128) ? S(0) : r.around<S>(4);
  p.max_consecutive_outliers = 1 + int(r.byte() % 8);
  Vector truth;
  for (int i = 0; i < N; ++i) truth(i) = S(double(p.prior(i)) + (double(r.byte()) - 127.5) / 64);
  const double noise = 0.1 * double(r.byte()) / 255.0;

  Rls rls;   // under test: plausible and hostile samples
  Rls twin;  // the plausible samples only
  const Status s = rls.configure(p);
  twin.configure(p);
  rep.check(std::strcmp(status_message(s), "unknown status") != 0, "configure status unknown");
  const bool configured = s == Status::Ok;
  if (configured) check_rls_state(rep, rls, p, -1);
  const int n = steps(r);
  int locked = 0;
  int twin_locked = 0;
  int rejected_run = 0;
  for (int k = 0; k < n; ++k) {
    if (r.chance(4)) rls.set_frozen(!rls.frozen());
    if (r.chance(2)) {
      rls.reset();
      twin.reset();
      rejected_run = 0;
    }
    Vector phi;
    for (int i = 0; i < N; ++i) phi(i) = S((double(r.byte()) - 127.5) / 64);
    S y = S(phi.template cast<double>().dot(truth.template cast<double>()) +
            noise * (double(r.byte()) - 127.5) / 127.5);
    S weight = S(1);
    const bool hostile = r.chance(48);
    if (hostile) {
      switch (r.byte() % 4) {
        case 0: phi(int(r.byte()) % N) = r.scalar<S>(); break;
        case 1: y = r.scalar<S>(); break;
        case 2: weight = r.scalar<S>(); break;
        default:
          for (int i = 0; i < N; ++i) phi(i) = r.scalar<S>();
          y = r.scalar<S>();
          break;
      }
    }
    const Vector x0 = rls.estimate();
    const typename Rls::Matrix p0 = rls.covariance();
    const std::uint32_t updates0 = rls.updates();
    const Status st = rls.update(phi, y, weight);
    rep.check(st == Status::Ok || st == Status::NonFiniteSample || st == Status::OutlierRejected ||
                  st == Status::NotConfigured,
              "RLS: unexpected update status", k);
    if (!configured) {
      rep.check(st == Status::NotConfigured, "RLS: unconfigured update not NotConfigured", k);
      continue;
    }
    check_rls_state(rep, rls, p, k);
    const bool bad = !phi.allFinite() || !finite(y) || !finite(weight) || weight < S(0);
    if (bad) rep.check(st == Status::NonFiniteSample, "RLS: non-finite sample accepted", k);
    const bool unchanged = same(x0, rls.estimate()) && same(p0, rls.covariance()) &&
                           updates0 == rls.updates();
    if (st != Status::Ok || rls.frozen() || weight == S(0))
      rep.check(unchanged, "RLS: a rejected, frozen or zero-weight sample changed the estimate", k);
    rejected_run = st == Status::OutlierRejected ? rejected_run + 1 : 0;
    rep.check(rejected_run <= p.max_consecutive_outliers, "RLS: gate locked the estimator out", k);
    if (!hostile) {
      const Status ts = twin.update(phi, y, weight);
      const bool absurd = !(double(rls.estimate().cwiseAbs().maxCoeff()) < kAbsurdEstimate);
      const bool lock = !absurd && !rls.frozen() && st == Status::NonFiniteSample &&
                        ts != Status::NonFiniteSample;
      locked = lock ? locked + 1 : 0;
      rep.check(locked <= kMaxLockedOut, "RLS: locked out by earlier hostile samples", k);
      const bool twin_absurd =
          !(double(twin.estimate().cwiseAbs().maxCoeff()) < kAbsurdEstimate);
      twin_locked = !twin_absurd && ts == Status::NonFiniteSample ? twin_locked + 1 : 0;
      rep.check(twin_locked <= kMaxLockedOut, "RLS: locked out by plausible samples", k);
    }
  }
}

template <class S>
void run_rls(Report& rep, Reader& r) {
  switch (r.byte() % 3) {
    case 0: run_rls_n<S, 1>(rep, r); break;
    case 1: run_rls_n<S, 2>(rep, r); break;
    default: run_rls_n<S, 3>(rep, r); break;
  }
}

//! v on the segment between lo and hi (either order).
template <class S>
bool between(S v, S lo, S hi) {
  return v >= std::min(lo, hi) && v <= std::max(lo, hi);
}

template <class S>
void check_identifier_state(Report& rep, const DriveIdentifier<S>& id,
                            const DriveIdentifierParams<S>& p, int k) {
  rep.check(id.inertia() >= p.inertia_min && id.inertia() <= p.inertia_max,
            "identified inertia outside its band (or NaN)", k);
  rep.check(id.resisting_torque() >= p.resisting_min && id.resisting_torque() <= p.resisting_max,
            "identified resisting torque outside its band (or NaN)", k);
  rep.check(finite(id.inertia_std()) && finite(id.resisting_torque_std()),
            "identification std not finite", k);
  rep.check(finite(id.last_speed()) && id.last_speed() >= S(0), "last_speed not finite", k);
  // What apply() uses: on the segment from the prior to the estimate, so inside the band too.
  const auto c = id.carried_estimate();
  rep.check(between(c(0), p.inertia_prior, id.inertia()) &&
                between(c(1), p.resisting_prior, id.resisting_torque()),
            "identification: carried estimate not between the prior and the estimate", k);
}

template <class S>
void run_identifier(Report& rep, Reader& r) {
  DriveIdentifierParams<S> p;
  p.torque_constant = r.around<S>(0.02);
  p.inertia_prior = r.around<S>(5e-4);
  p.inertia_prior_std = r.around<S>(2.5e-4);
  p.inertia_min = r.around<S>(2.5e-4);
  p.inertia_max = r.around<S>(1e-3);
  p.resisting_prior = r.around<S>(2e-3);
  p.resisting_prior_std = r.around<S>(5e-3);
  p.resisting_min = r.around<S>(-0.01);
  p.resisting_max = r.around<S>(0.02);
  p.current_noise_std = r.around<S>(0.01);
  p.acceleration_noise_std = r.chance(128) ? S(0) : r.around<S>(0.5);
  p.forgetting = r.chance(60) ? S(1) : r.around<S>(0.999);
  p.current_filter_time = r.chance(128) ? S(0) : r.around<S>(0.02);
  p.sample_period = r.around<S>(1e-3);
  p.min_speed = r.around<S>(0.05);
  p.outlier_gate = r.around<S>(5);
  p.current_spike_gate = r.chance(128) ? S(0) : r.around<S>(1);
  const double inertia = 6.5e-4 * std::pow(2.0, (double(r.byte()) - 127.5) / 128);
  const double resisting = 3e-3 * (double(r.byte()) - 64) / 64;
  const double kt = double(p.torque_constant);
  DriveIdentifier<S> id;    // under test
  DriveIdentifier<S> twin;  // the plausible samples only
  const Status s = id.configure(p);
  twin.configure(p);
  rep.check(std::strcmp(status_message(s), "unknown status") != 0, "configure status unknown");
  const bool configured = s == Status::Ok;
  if (configured) check_identifier_state(rep, id, p, -1);
  PredictiveStopParams<S> model;  // a valid controller model for apply()
  model.coulomb_torque = r.around<S>(0);
  model.viscous_coefficient = r.around<S>(0);
  Motion<S> motion(r);
  const int n = steps(r);
  int locked = 0;
  int twin_locked = 0;
  bool remembers = false;
  const bool caller_sign = r.chance(4);  // DriveSample::sign_regressor given (tf should be 0)
  for (int k = 0; k < n; ++k) {
    if (r.chance(3)) id.set_frozen(!id.frozen());
    DriveSample<S> d;
    const Estimate<S> clean = motion.clean(k);
    d.estimate = motion.sample(r, k);
    const double w = double(clean.speed);
    const double current =
        (inertia * double(clean.acceleration) + resisting * (w > 0 ? 1 : (w < 0 ? -1 : 0))) / kt;
    d.current = S(current * (1 + 0.01 * (double(r.byte()) - 127.5) / 127.5));
    const bool hostile_current = r.chance(16);
    if (hostile_current) d.current = r.scalar<S>();
    if (r.chance(8)) d.flags = std::uint8_t(1 + r.byte() % 255);
    // A caller that filters both sides itself passes the (here unfiltered) sign; sometimes garbage.
    bool hostile_sign = false;
    if (caller_sign) {
      d.sign_regressor = S(w > 0 ? 1 : (w < 0 ? -1 : 0));
      hostile_sign = r.chance(32);
      if (hostile_sign) d.sign_regressor = r.scalar<S>();
    }
    const bool plausible = d.flags == 0 && !hostile_current && !hostile_sign &&
                           std::abs(current) < 1e3 &&
                           std::memcmp(&d.estimate, &clean, sizeof clean) == 0 &&
                           finite_estimate(clean) && std::abs(double(clean.speed)) < 1e4 &&
                           std::abs(double(clean.acceleration)) < 1e5;
    const S j0 = id.inertia(), t0 = id.resisting_torque();
    const S sj0 = id.inertia_std(), st0 = id.resisting_torque_std();
    const Status st = id.update(d);
    rep.check(st == Status::Ok || st == Status::NonFiniteSample || st == Status::OutlierRejected ||
                  st == Status::Fault || st == Status::NotConfigured,
              "identifier: unexpected update status", k);
    if (!configured) {
      rep.check(st == Status::NotConfigured, "identifier: unconfigured update not NotConfigured",
                k);
      continue;
    }
    check_identifier_state(rep, id, p, k);
    const bool unchanged = j0 == id.inertia() && t0 == id.resisting_torque() &&
                           sj0 == id.inertia_std() && st0 == id.resisting_torque_std();
    if (d.flags != 0) rep.check(st == Status::Fault, "identifier: flagged sample not Fault", k);
    else if (!finite(d.estimate.speed) || !finite(d.estimate.acceleration) ||
             !finite(d.estimate.time) || !finite(d.current))
      rep.check(st == Status::NonFiniteSample, "identifier: non-finite sample accepted", k);
    if (st != Status::Ok || id.frozen())
      rep.check(unchanged, "identifier: a rejected or frozen sample changed the estimate", k);
    // The current's low-pass remembers an absurd finite current (1e265 A) for thousands of
    // samples by design: the lock-out check then holds only for the unfiltered identifier.
    if (hostile_current && finite(d.current) && p.current_filter_time > S(0)) remembers = true;
    if (plausible) {
      const Status ts = twin.update(d);
      const bool absurd = !(std::abs(double(id.inertia())) < kAbsurdEstimate &&
                            std::abs(double(id.resisting_torque())) < kAbsurdEstimate);
      const bool lock = !remembers && !absurd && !id.frozen() &&
                        st == Status::NonFiniteSample && ts != Status::NonFiniteSample;
      locked = lock ? locked + 1 : 0;
      rep.check(locked <= kMaxLockedOut, "identifier: locked out by earlier hostile samples", k);
      const bool twin_absurd = !(std::abs(double(twin.inertia())) < kAbsurdEstimate &&
                                 std::abs(double(twin.resisting_torque())) < kAbsurdEstimate);
      twin_locked = !twin_absurd && ts == Status::NonFiniteSample ? twin_locked + 1 : 0;
      rep.check(twin_locked <= kMaxLockedOut, "identifier: locked out by plausible samples", k);
    }
  }
  if (configured && validate(model) == Status::Ok) {
    const S dir = r.chance(128) ? S(1) : S(-1);
    rep.check(validate(id.apply(model, dir)) == Status::Ok,
              "identifier: apply() of a valid model does not validate");
  }
}

//! Braking samples the fuzzed learner keeps per stop (small, so a fit stays cheap and a long
//! stop overflows the buffer).
inline constexpr int kLearnerCapacity = 48;

template <class S>
bool finite_model(const BrakingModel<S>& m) {
  return finite(m.deceleration) && finite(m.dead_time) && finite(m.brake_lag);
}

template <class S, int C>
void check_learner_state(Report& rep, const BrakingLearner<S, C>& l,
                         const BrakingLearnerParams<S>& p, int k) {
  const BrakingModel<S> m = l.model();
  const BrakingModel<S> sd = l.std_dev();
  rep.check(m.deceleration >= p.lower.deceleration && m.deceleration <= p.upper.deceleration &&
                m.dead_time >= p.lower.dead_time && m.dead_time <= p.upper.dead_time &&
                m.brake_lag >= p.lower.brake_lag && m.brake_lag <= p.upper.brake_lag,
            "learned braking model outside its band (or NaN)", k);
  const auto& c = l.covariance();
  rep.check(finite_model(sd) && c.allFinite(), "learner uncertainty not finite", k);
  // bound(): variances never above the prior's (rounding of the rescale allowed; compared as
  // variances, since a σ² in the subnormal range has lost its relative precision).
  const S tol = S(1) + S(64) * std::numeric_limits<S>::epsilon();
  const S floor = std::numeric_limits<S>::min();
  const S prior[3] = {p.prior_std.deceleration, p.prior_std.dead_time, p.prior_std.brake_lag};
  for (int i = 0; i < 3; ++i)
    rep.check(c(i, i) <= prior[i] * prior[i] * tol + floor,
              "learner uncertainty wider than the prior", k);
}

template <class S>
void run_learner(Report& rep, Reader& r) {
  BrakingLearnerParams<S> p;
  p.prior = {r.around<S>(44), r.around<S>(0.02), r.around<S>(0.005)};
  p.prior_std = {r.around<S>(15), r.around<S>(0.008), r.around<S>(0.004)};
  p.lower = {r.around<S>(5), r.around<S>(0), r.around<S>(0)};
  p.upper = {r.around<S>(400), r.around<S>(0.1), r.around<S>(0.05)};
  p.drift_std = {r.around<S>(0.5), r.around<S>(2e-4), r.around<S>(2e-4)};
  p.trend_prior_std = r.around<S>(0.3);
  p.trend_drift_std = r.around<S>(0.02);
  p.brake_share = r.around<S>(0.9);
  p.angle_noise_std = r.around<S>(1e-3);
  p.angle_prior_std = r.around<S>(0.02);
  p.speed_prior_std = r.around<S>(0.3);
  p.settle_prior_std = r.chance(128) ? S(0) : r.around<S>(3e-4);
  p.viscous_rate = r.chance(128) ? S(0) : r.around<S>(0.02);
  p.rest_angle_std = r.chance(40) ? S(0) : r.around<S>(5e-4);
  p.robust_threshold = r.around<S>(3);
  p.iterations = r.chance(200) ? 1 + int(r.byte() % 12) : int(r.byte()) - 20;  // cost: few
  p.min_samples = r.chance(200) ? 8 : int(r.byte() % 16);
  BrakingLearner<S, kLearnerCapacity> l;
  const Status s = l.configure(p);
  rep.check(std::strcmp(status_message(s), "unknown status") != 0, "configure status unknown");
  const bool configured = s == Status::Ok;
  if (configured) check_learner_state(rep, l, p, -1);
  const double ts = double(r.around<S>(1e-3));
  const int stops = 1 + r.byte() % 3;
  for (int stop = 0; stop < stops; ++stop) {
    if (r.chance(8)) l.set_frozen(!l.frozen());
    if (r.chance(8)) {
      const S share = r.chance(128) ? r.around<S>(0.9) : r.scalar<S>();
      const Status ss = l.set_brake_share(share);
      rep.check((ss == Status::Ok) == (share >= S(0) && share <= S(1)), "set_brake_share status");
    }
    if (r.chance(8)) {
      const S rate = r.chance(128) ? r.around<S>(0.02) : r.scalar<S>();
      const Status ss = l.set_viscous_rate(rate);
      rep.check((ss == Status::Ok) == (finite(rate) && rate >= S(0)), "set_viscous_rate status");
    }
    if (r.chance(8)) {
      const S angle = r.chance(128) ? r.around<S>(1e-3) : r.scalar<S>();
      const S speed = r.chance(128) ? r.around<S>(0.01) : r.scalar<S>();
      const Status ss = l.set_command_prior_std(angle, speed);
      if (ss == Status::Ok)
        rep.check(finite(angle) && angle > S(0) && finite(speed) && speed > S(0),
                  "set_command_prior_std accepted a bad σ");
    }
    if (r.chance(8)) {
      const S noise = r.scalar<S>();
      const S rest = r.scalar<S>();
      const Status ss = l.set_measurement_noise(noise, rest);
      rep.check((ss == Status::Ok) == (finite(noise) && noise > S(0) && finite(rest) &&
                                       rest >= S(0)),
                "set_measurement_noise status");
    }
    // A stop of a plant near the belief: command, dead time, lagged brake, rest.
    const double a = double(p.prior.deceleration) * std::pow(2.0, (double(r.byte()) - 127.5) / 128);
    const double td = double(p.prior.dead_time) * double(r.byte()) / 128;
    const double tb = double(p.prior.brake_lag) * double(r.byte()) / 128;
    const double share = double(p.brake_share);
    double w0 = double(r.around<S>(2.5));
    if (r.chance(128)) w0 = -w0;
    const double t_c = double(r.around<S>(0.5));
    const double angle0 = double(r.around<S>(1.0));
    const double noise = 1e-3 * double(r.byte()) / 255.0;
    const double dir = w0 < 0 ? -1 : 1;
    const double w = std::abs(w0);
    const double us = brake_transient_stop_time(w, share * a, a, tb);
    const double rest = angle0 + dir * BrakingLearner<double>::travel(td + us + 1, a, td, tb, w,
                                                                       share, us);
    const S ct = r.chance(8) ? r.scalar<S>() : S(t_c);
    const S ca = r.chance(8) ? r.scalar<S>() : S(angle0);
    const S cw = r.chance(8) ? r.scalar<S>() : S(w0);
    const S cacc = r.chance(8) ? r.scalar<S>() : S(0);  // the drive's acceleration through τ_d
    const S ckick = r.chance(8) ? r.scalar<S>() : S(0);  // the current's kick at the onset
    const Status bs = l.begin_stop(ct, ca, cw, cacc, ckick);
    if (!configured) rep.check(bs == Status::NotConfigured, "learner: unconfigured begin_stop");
    // The learner sees the instant as a Time<S>: in the float build one beyond ±2³⁰ s (a random
    // huge float) is not a finite instant (time.hpp), whatever the float itself is.
    else if (!finite(Time<S>(ct)) || !finite(ca) || !finite(cw) || cw == S(0) || !finite(cacc) ||
             !finite(ckick))
      rep.check(bs == Status::NonFiniteSample, "learner: non-finite begin_stop accepted");
    else rep.check(bs == Status::Ok, "learner: valid begin_stop refused");
    const int n = 1 + int(r.byte()) % 96;
    const double frac = double(r.byte()) / 256;
    for (int k = 0; k < n; ++k) {
      const double t = t_c + (k + frac) * ts;
      S st = S(t);
      S sa = S(angle0 + dir * BrakingLearner<double>::travel(t - t_c, a, td, tb, w, share, us) +
               noise * (double(r.byte()) - 127.5) / 127.5);
      std::uint8_t flags = 0;
      if (r.chance(12)) {
        switch (r.byte() % 3) {
          case 0: st = r.scalar<S>(); break;
          case 1: sa = r.scalar<S>(); break;
          default: flags = std::uint8_t(1 + r.byte() % 255); break;
        }
      }
      const Status as = l.add_sample(st, sa, flags);
      if (bs != Status::Ok) rep.check(as == Status::NotConfigured, "learner: sample while idle");
      else if (flags != 0) rep.check(as == Status::Fault, "learner: flagged sample not Fault");
      else if (!finite(Time<S>(st)) || !finite(sa))
        rep.check(as == Status::NonFiniteSample, "learner: non-finite sample accepted");
      else rep.check(as == Status::Ok, "learner: valid sample refused");
    }
    if (r.chance(4)) {  // a dated actuation (the bridge's cut-off)
      const S od = r.chance(8) ? r.scalar<S>() : S(td);
      const S os = r.chance(8) ? r.scalar<S>() : S(2e-4);
      const Status st = l.observe_dead_time(od, os);
      if (bs != Status::Ok)
        rep.check(st == Status::NotConfigured, "learner: observation while idle");
      else rep.check((st == Status::Ok) == (finite(od) && od >= S(0) && finite(os) && os > S(0)),
                     "learner: observe_dead_time status");
    }
    const BrakingModel<S> m0 = l.model();
    const typename BrakingLearner<S, kLearnerCapacity>::ModelMatrix c0 = l.covariance();
    const int stops0 = l.stops();
    const S rest_given = r.chance(32) ? r.scalar<S>() : S(rest);
    const Status fs = l.finish_stop(rest_given);
    rep.check(fs == Status::Ok || fs == Status::TooFewSamples || fs == Status::NonFiniteSample ||
                  fs == Status::InvalidCovarianceBound || fs == Status::NotConfigured,
              "learner: unexpected finish_stop status");
    if (bs != Status::Ok) rep.check(fs == Status::NotConfigured, "learner: finish while idle");
    if (!configured) continue;
    check_learner_state(rep, l, p, stop);
    const BrakingModel<S> m1 = l.model();
    const bool unchanged = m0.deceleration == m1.deceleration && m0.dead_time == m1.dead_time &&
                           m0.brake_lag == m1.brake_lag && same(c0, l.covariance());
    if (fs != Status::Ok || l.frozen())
      rep.check(unchanged && stops0 == l.stops(),
                "learner: a failed or frozen stop changed the belief");
    else rep.check(l.stops() == stops0 + 1, "learner: an Ok stop not counted");
    if (fs == Status::Ok) {
      const BrakingFit<S>& f = l.last_fit();
      rep.check(finite_model(f.fitted) && finite_model(f.alone_std) && finite(f.residual_rms) &&
                    finite(f.noise_ratio) && finite(f.command_angle) &&
                    finite(f.command_speed) && finite(f.predicted_rest) && finite(l.trend()) &&
                    finite(l.trend_std()),
                "learner: Ok fit with a non-finite field");
      const BrakingModel<S> carried = l.carried_model();
      const BrakingModel<S> now = l.model();
      rep.check(between(carried.deceleration, p.prior.deceleration, now.deceleration) &&
                    between(carried.dead_time, p.prior.dead_time, now.dead_time) &&
                    between(carried.brake_lag, p.prior.brake_lag, now.brake_lag),
                "learner: the carried model is not between the prior and the belief");
      const BrakingModel<S> next = l.predicted_model();
      rep.check(next.deceleration >= p.lower.deceleration &&
                    next.deceleration <= p.upper.deceleration,
                "learner: the next stop's belief left the band");
    }
  }
  if (configured) {
    PredictiveStopParams<S> model;
    model.coulomb_torque = r.around<S>(0);
    model.load_torque = r.around<S>(0);
    const S dir = r.chance(128) ? S(1) : S(-1);
    if (validate(model) == Status::Ok)
      rep.check(validate(l.apply(model, dir)) == Status::Ok,
                "learner: apply() of a valid model does not validate");
  }
}

template <class S>
void run_terminal(Report& rep, Reader& r) {
  TerminalCorrectionParams<S> p;
  p.gain = r.around<S>(0.5);
  p.max_offset = r.around<S>(0.035);
  TerminalCorrection<S> c;
  const Status s = c.configure(p);
  rep.check(std::strcmp(status_message(s), "unknown status") != 0, "configure status unknown");
  const bool configured = s == Status::Ok;
  double target = double(r.around<S>(1.5));
  double bias = double(r.around<S>(0.01)) * (r.chance(128) ? 1 : -1);
  if (!(std::abs(target) < 1e6)) target = 1.5;  // the plausible stops (hostile ones below)
  if (!(std::abs(bias) < 1)) bias = 0.01;
  const int n = steps(r);
  for (int k = 0; k < n; ++k) {
    if (r.chance(4)) c.set_frozen(!c.frozen());
    const S aimed = c.aimed_target(S(target));
    S rest = S(double(aimed) + bias);  // a constant bias, no noise
    S tgt = S(target);
    const bool hostile = r.chance(32);
    if (hostile) {
      if (r.chance(128)) rest = r.scalar<S>();
      else tgt = r.scalar<S>();
    }
    const S o0 = c.offset(), e0 = c.last_error();
    const int stops0 = c.stops();
    const Status st = c.update(rest, tgt);
    if (!configured) {
      rep.check(st == Status::NotConfigured, "terminal: unconfigured update", k);
      continue;
    }
    rep.check(st == Status::Ok || st == Status::NonFiniteSample, "terminal: unexpected status", k);
    rep.check(finite(c.offset()) && std::abs(c.offset()) <= p.max_offset,
              "terminal: offset outside its band (or NaN)", k);
    rep.check(finite(c.last_error()), "terminal: last error not finite", k);
    rep.check(finite(c.aimed_target(S(target))), "terminal: aimed target not finite", k);
    if (!finite(rest) || !finite(tgt)) {
      rep.check(st == Status::NonFiniteSample, "terminal: non-finite input accepted", k);
    }
    if (st != Status::Ok)
      rep.check(c.offset() == o0 && c.last_error() == e0 && c.stops() == stops0,
                "terminal: a rejected stop changed the state", k);
    if (c.frozen()) rep.check(c.offset() == o0, "terminal: frozen offset changed", k);
    if (!hostile && st == Status::Ok && !c.frozen() && std::abs(bias) <= double(p.max_offset)) {
      // o ← o − g·(o + bias) contracts towards −bias (the clamp only helps).
      const double before = std::abs(double(o0) + bias);
      const double after = std::abs(double(c.offset()) + bias);
      const double slack = 8 * double(std::numeric_limits<S>::epsilon()) *
                           (std::abs(target) + std::abs(bias) + double(p.max_offset));
      rep.check(after <= before + slack, "terminal: the offset moved away from the bias", k);
    }
  }
}

}  // namespace predstop::fuzz
