// Adaptation study (not a unit test): runs the adaptive law on the thesis plant (Appendix C
// reference and disturbance, case 1: 80 kg, 1 s stride, 3 cycles) under named configurations
// and prints one row of metrics per run. Usage: talus_adaptive_study [csv_dir]
#include <cmath>
#include <cstdio>
#include <string>

#include "thesis_harness.hpp"

using namespace talus::adaptive;
using namespace talus::adaptive::harness;

static void header() {
  std::printf("%-30s %-6s %8s %8s %8s %8s | %7s %7s %7s %7s | %6s %7s %8s\n", "config", "status", "einfR_mm",
              "einfL_mm", "erms_L", "n2", "Fmax", "F0_50ms", "FmaxL", "FrmsL", "d_rms", "dhat_rms", "dhat_err");
}

static Metrics row(const std::string& name, const AdaptiveLawParams& p, Scenario sc, const std::string& csv_dir) {
  AdaptiveBacksteppingLaw law(p);
  if (!csv_dir.empty()) sc.csv_path = csv_dir + "/" + name + ".csv";
  const Metrics m = run_closed_loop(law, sc);
  std::printf("%-30s %-6s %8.3f %8.3f %8.4f %8.3f | %7.0f %7.0f %7.0f %7.0f | %6.0f %7.1f %8.1f\n", name.c_str(),
              m.faulted ? "FAULT" : "ok", m.e_inf_run_m * 1e3, m.e_inf_last_m * 1e3, m.e_rms_last_m * 1e3, m.e_norm2_m,
              m.f_max_n, m.f_max_start_n, m.f_max_last_n, m.f_rms_last_n, m.d_rms_n, m.dhat_rms_n, m.dhat_err_rms_n);
  if (m.faulted) std::printf("    fault: %s\n", to_string(m.reason));
  std::fflush(stdout);
  return m;
}

struct GainSet {
  const char* name;
  double pole, ke2, ke3;
};

static AdaptiveLawParams modal(int q, double pole, double ke2, double ke3, double gamma) {
  AdaptiveLawParams p;
  p.observer.q = q;
  p.gains.x_poles_radps = {pole - 0.2, pole + 0.2};
  p.gains.ke2 = ke2;
  p.gains.ke3 = ke3;
  p.gains.gamma = gamma;
  return p;
}

int main(int argc, char** argv) {
  const std::string csv_dir = argc > 1 ? argv[1] : "";
  const std::string mode = argc > 2 ? argv[2] : "all";
  Scenario sc;
  header();
  if (mode == "doc") {
    // The rows and traces quoted in docs/controllers-adaptive.md.
    AdaptiveLawParams t = thesis_params(1);
    t.blend_time_s = 0.2;
    row("published_gamma1e-11", t, sc, csv_dir);
    t.gains.gamma = 0.0;
    row("published_gamma0", t, sc, csv_dir);
    AdaptiveLawParams tq2 = thesis_params(2);
    tq2.blend_time_s = 0.2;
    row("published_q2_gamma1e-11", tq2, sc, csv_dir);
    AdaptiveLawParams hi = modal(1, -850.7, 1800, 3800, 1e-11);
    row("appC_gains_modal_g1e-11", hi, sc, csv_dir);
    for (int q = 1; q <= 3; ++q) {
      AdaptiveLawParams r = recommended_params(q);
      row("recommended_q" + std::to_string(q), r, sc, csv_dir);
      r.gains.gamma = 0.0;
      row("recommended_q" + std::to_string(q) + "_gamma0", r, sc, csv_dir);
    }
    AdaptiveLawParams lo = modal(1, -200, 420, 900, 1e-11);
    lo.blend_time_s = 0.1;
    row("low_gain_q1_g1e-11", lo, sc, csv_dir);
    lo.gains.gamma = 0.0;
    row("low_gain_q1_gamma0", lo, sc, csv_dir);
    for (double w : {80.0, 60.0})
      for (double T : {1.0, 0.7}) {
        Scenario s2;
        s2.weight_kg = w;
        s2.stride_s = T;
        char nm[64];
        std::snprintf(nm, sizeof nm, "case_W%.0f_T%.1f_published", w, T);
        AdaptiveLawParams a = thesis_params(1);
        a.blend_time_s = 0.2;
        row(nm, a, s2, "");
        std::snprintf(nm, sizeof nm, "case_W%.0f_T%.1f_recommended", w, T);
        row(nm, recommended_params(1), s2, "");
      }
    return 0;
  }
  if (mode == "extra") {
    for (double gam : {1e-12, 1e-11, 1e-10, 1e-9})
      for (int q : {1, 3}) {
        row("hi_q" + std::to_string(q) + "_g" + std::to_string(std::log10(gam)).substr(0, 3),
            modal(q, -850.7, 1800, 3800, gam), sc, csv_dir);
        row("mid_q" + std::to_string(q) + "_g" + std::to_string(std::log10(gam)).substr(0, 3),
            modal(q, -400, 850, 1800, gam), sc, csv_dir);
      }
    for (double dt : {2e-5, 5e-5, 1e-4, 2e-4}) {
      AdaptiveLawParams p = modal(1, -400, 850, 1800, 1e-12);
      p.dt_s = dt;
      row("mid_q1_g-12_dt" + std::to_string(dt * 1e6).substr(0, 3) + "us", p, sc, csv_dir);
      p = modal(1, -850.7, 1800, 3800, 0.0);
      p.dt_s = dt;
      row("hi_q1_g0_dt" + std::to_string(dt * 1e6).substr(0, 3) + "us", p, sc, csv_dir);
    }
    for (double rho : {0.05, 0.2, 1.0}) {
      AdaptiveLawParams p = modal(1, -400, 850, 1800, 1e-12);
      p.gains.rho2 = p.gains.rho3 = rho;
      row("mid_q1_g-12_rho" + std::to_string(rho).substr(0, 4), p, sc, csv_dir);
    }
    for (double bt : {0.05, 0.1}) {
      AdaptiveLawParams p = modal(1, -400, 850, 1800, 1e-12);
      p.blend_time_s = bt;
      row("mid_q1_g-12_blend" + std::to_string(bt).substr(0, 4), p, sc, csv_dir);
    }
    return 0;
  }
  // 1) The thesis law as published (App. C gains, companion pair, gamma = 1e-11).
  for (int q = 1; q <= 2; ++q) {
    AdaptiveLawParams p = thesis_params(q);
    p.blend_time_s = 0.2;
    const std::string base = "thesis_q" + std::to_string(q);
    row(base, p, sc, csv_dir);
    p.gains.gamma = 0.0;
    row(base + "_gamma0", p, sc, csv_dir);
  }
  {
    AdaptiveLawParams p = thesis_params(1);
    p.force_fault_n = 1e9;
    row("thesis_q1_thesis_start", p, sc, csv_dir);
  }
  // 2) Modal pair, gain sets x adaptation.
  const GainSet sets[] = {
      {"hi", -850.7, 1800, 3800}, {"mid", -400, 850, 1800}, {"lo", -200, 420, 900}, {"vlo", -100, 210, 450}};
  for (const GainSet& gs : sets) {
    for (int q : {1, 3}) {
      AdaptiveLawParams p;
      p.observer.q = q;
      p.gains.x_poles_radps = {gs.pole - 0.2, gs.pole + 0.2};
      p.gains.ke2 = gs.ke2;
      p.gains.ke3 = gs.ke3;
      char name[64];
      for (double gam : {0.0, 1e-16, 1e-15, 1e-14, 1e-13, 1e-12}) {
        p.gains.gamma = gam;
        std::snprintf(name, sizeof name, "%s_q%d_g%.0e", gs.name, q, gam);
        row(name, p, sc, csv_dir);
      }
      p.gains.gamma = 0.0;
      for (int i = 1; i <= q; ++i) p.theta_prior_omegas_radps.push_back(2 * M_PI * i);
      std::snprintf(name, sizeof name, "%s_q%d_prior_g0", gs.name, q);
      row(name, p, sc, csv_dir);
      p.gains.gamma = 1e-15;
      std::snprintf(name, sizeof name, "%s_q%d_prior_g1e-15", gs.name, q);
      row(name, p, sc, csv_dir);
    }
  }
  return 0;
}
