/// \file PeriodicRun.cpp
/// \brief The periodic recipe runs (host/app/lab/PeriodicRun.hpp), compiled once per
///        enabled backend.
#include "host/app/lab/PeriodicRun.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "host/app/lab/LabRunOutputs.hpp"
#include "host/app/lab/ResumePoint.hpp"
#include "host/app/lab/TimeSeries.hpp"
#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/common/StopSignal.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemRun.hpp"
#include "host/dem/DemSnapshot.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/homog/MaterialRows.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "host/lab/Equilibrium.hpp"
#include "host/lab/PeriodicRunConsolidate.hpp"
#include "host/lab/Preparation.hpp"

namespace grainlab {
namespace lab {

dem::DemSetup periodic_recipe_setup(const LabRecipe& recipe, const StageRecipe& stage,
                                    const std::vector<morphology::LevelSetGrain>& morphologies) {
  const auto* ins = std::get_if<InsertStage>(&stage.stage);
  require(ins, "lab stage '", stage.name, "' (", stage.type,
          "): a periodic specimen is made by an insert stage");
  PeriodicSpecimenOptions o;
  o.grains = ins->grains;
  o.solid_fraction = ins->solid_fraction;
  o.material = recipe.material;
  o.seed = recipe.seed;
  o.attempts_per_grain = std::max(1, ins->max_attempts / std::max(1, ins->grains));
  o.dt_safety = recipe.engine.dt_safety;
  dem::DemSetup s;
  try {
    s = periodic_random_setup(morphologies, o);
  } catch (const Error& e) {
    throw Error(cat("lab stage '", stage.name, "' (insert, periodic): ", e.what()));
  }
  s.config = recipe.engine;
  return s;
}

LabSample periodic_lab_sample(const PeriodicSample& p, const PeriodicCell& cell, const std::string& stage,
                              const EquilibriumState& equilibrium) {
  LabSample s;
  s.stage = stage;
  s.step = p.step;
  s.time = p.time;
  for (int a = 0; a < 3; ++a) {
    s.box[a] = cell.h[a][a];
    s.strain[a] = p.strain[4 * a];
    s.wall_stress[a] = p.stress[4 * a];
  }
  s.p = p.pressure;
  s.q = p.deviatoric;
  s.void_ratio = p.void_ratio;
  s.inertial_number = p.inertial_number;
  s.unbalanced_force_ratio = equilibrium.unbalanced_force_ratio;
  s.kinetic_energy_ratio = equilibrium.kinetic_energy_ratio;
  return s;
}

template <class ExecSpace>
LabRunRecord run_periodic_recipe(const LabRecipe& recipe, const std::string& dir, bool progress, bool resume_run) {
  using Clock = std::chrono::steady_clock;
  using Engine = dem::DemEngine<ExecSpace>;
  const auto t0 = Clock::now();
  LabRunRecord rec = begin_lab_run(recipe, dir);
  ResumePoint resume(recipe, dir, resume_run, rec);
  const ResumeProgress& rp = resume.progress();
  const auto elapsed = [&] {
    return resume.wall_before() + std::chrono::duration<double>(Clock::now() - t0).count();
  };
  write_run_record(rec, dir);  // the manifest from the start: status "running"
  std::string current = "(setup)";
  try {
    dem::DemCheckpoint start;
    std::vector<morphology::LevelSetGrain> morph;
    std::unique_ptr<Engine> owner;
    // Periodic stages resume from their start: the checkpoint of the stage before.
    const size_t first = resume.resumed() && !rp.checkpoint.empty() ? rp.stage : 0;
    if (first > 0) {
      const dem::DemCheckpoint c = dem::read_dem_checkpoint(dir + "/checkpoints/" + rp.checkpoint);
      morph = c.morphologies;
      owner = std::make_unique<Engine>(morph, c.state);
    } else {
      morph = recipe_morphologies(recipe, recipe.start.empty() ? nullptr : &start);
      if (recipe.start.empty()) {
        owner = std::make_unique<Engine>(morph, periodic_recipe_setup(recipe, recipe.stages[0], morph));
      } else {
        require(start.state.setup.specimens.size() == 1 && start.state.setup.specimens[0].periodic, "recipe '",
                recipe.path, "': [run] boundary = \"periodic\" needs a periodic start checkpoint; '",
                recipe.start, "' holds a wall-bounded specimen (or several specimens)");
        owner = std::make_unique<Engine>(morph, start.state);
      }
    }
    Engine& engine = *owner;
    rec.grains = engine.n_grains();
    rec.dt = engine.dt();
    const dem::DemSetup& setup = engine.setup();
    const double mu_material = setup.materials[0].friction ? setup.materials[0].mu : 0.0;
    PeriodicLabSettings base;
    base.servo.diameter = mean_grain_diameter(setup, morph);
    base.servo.density = setup.materials[0].density;
    base.progress = progress;

    TimeSeries series(lab_timeseries_columns());
    io::MaterialDataSet data = lab_run_material_data(recipe);
    data.provenance.emplace_back("boundary", "periodic");
    dem::Mat3d reference{};  // cell at the start of the first loading stage (material-data strain)
    bool have_reference = false;
    if (first > 0) {
      resume.restore_outputs(series, data);
      have_reference = rp.have_reference;
      for (size_t i = 0; i < 9 && i < rp.reference.size(); ++i) reference[i] = rp.reference[i];
    } else {
      rec.stages.clear();
    }
    LabRunOutputs<Engine> out(recipe, dir, engine, morph, rec, series, data);
    if (first > 0) out.restore(rp.snapshots, rp.next_snapshot);
    // The resume point (checkpoints/resume.json): the start of the next stage.
    const auto write_resume = [&](size_t stage, const std::string& checkpoint) {
      ResumeProgress p;
      p.stage = stage;
      p.checkpoint = checkpoint;
      p.step = engine.steps();
      p.have_reference = have_reference;
      for (int i = 0; i < 9; ++i) p.reference.push_back(reference[i]);
      p.snapshots = out.snapshots();
      p.next_snapshot = out.next_snapshot();
      resume.write(p, series, data, rec);
    };
    if (first == 0) write_resume(0, "");  // nothing to continue from yet: a resume starts over

    for (size_t k = first; k < recipe.stages.size(); ++k) {
      const StageRecipe& st = recipe.stages[k];
      current = st.name;
      const bool prep = is_preparation(st.stage);
      if (!prep && !have_reference) {
        reference = dem::cell_matrix(engine.cell(0));
        have_reference = true;
      }
      homog::Homogenizer<ExecSpace> homog(engine, homog::regions_periodic_cells(engine));
      io::Trajectory* traj = nullptr;
      if (!prep && recipe.output.material_data) {
        traj = &data.add_trajectory(st.name, {}, {{"stage", st.type}});
        // Kinematic strain and curvature (gam_*, kap_*) since the stage start, as in the
        // wall-bounded runs: the region is the cell, its boundary particles those of the
        // cell faces at the stage start (regions_periodic_cells, built just above).
        homog.set_reference(engine);
      }
      StageEnergyBalance balance;
      balance.start(engine.energies()[0]);
      int64_t last_step = -1;
      LabSample last;
      const auto observer = [&](const PeriodicSample& p) {
        if (p.step == last_step) return;
        last_step = p.step;
        const auto geo = homog::periodic_cell_geometry(engine, 0);
        homog.set_region_geometry(0, geo.first, geo.second);
        const homog::MicroState m = homog.compute(engine)[0];
        const dem::DemEnergyReport e = engine.energies()[0];
        balance.work_lw = p.stress_work;  // V sigma : L dt since the stage start (shear included)
        last = periodic_lab_sample(p, engine.cell(0), st.name, equilibrium_ratios(engine));
        series.append(st.name, lab_timeseries_row(last, m, e, balance));
        if (const int sig = stop_requested()) {
          // Periodic stages resume from their start: the time series so far, then the stop.
          series.write_csv(dir + "/timeseries.csv");
          series.write_hdf5(dir + "/timeseries.h5");
          rec.stopped_stage = st.name;
          rec.stopped_step = p.step;
          rec.stopped_signal = signal_name(sig);
          finish_run_record(rec, dir, "interrupted", elapsed());
          throw Interrupted(sig, cat("periodic run '", recipe.name, "' stopped by ", signal_name(sig),
                                     " in stage '", st.name, "' at step ", p.step, "; ",
                                     resume_hint(rec, dir, " (the stage's start)")));
        }
        if (traj) {
          const std::vector<double> row =
              homog::dem_material_row(m, dem::periodic_mandel_strain(engine.cell(0), reference));
          traj->values.insert(traj->values.end(), row.begin(), row.end());
        }
        out.interval_snapshot(st.name, p.step);
      };
      StageReport report;
      const int64_t steps0 = engine.steps();
      const double time0 = engine.time();
      const auto w0 = Clock::now();
      const double dt = engine.dt();
      // Steps at the rate cap of pressure p for a strain `strain`, with a margin of 4.
      const auto steps_for = [&](const dem::PeriodicServoSettings& s, double strain, double p) {
        return checked_count(4.0 * strain / (dem::periodic_rate_cap(s, p) * dt), kMaxSteps,
                             std::string("periodic stage: steps"), "the most steps a stage may take") +
               10000;
      };
      const auto every = [&](int64_t given, const dem::PeriodicServoSettings& s, double p) {
        return given > 0
                   ? given
                   : std::max<int64_t>(1, checked_count(1e-4 / (dem::periodic_rate_cap(s, p) * dt), kMaxSteps,
                                                  std::string("periodic stage: steps"),
                                                  "the most steps a stage may take"));
      };
      try {
        PeriodicLabSettings ls = base;
        if (std::holds_alternative<InsertStage>(st.stage)) {
          PeriodicLab<ExecSpace> lab(engine, ls);
          observer(lab.sample());
          report.equilibrium_met = true;
          report.summary = cat("inserted ", engine.n_grains(), " grains into a periodic cube of side ",
                               engine.cell(0).h[0][0], " m, void ratio ", last.void_ratio);
        } else if (const auto* con = std::get_if<ConsolidateStage>(&st.stage)) {
          const PeriodicConsolidation c =
              con->target_void_ratio > 0 ? consolidate_periodic_to_void_ratio(engine, morph, ls, *con,
                                                                              mu_material, st.name, observer)
                                         : consolidate_periodic(engine, ls, *con, con->friction,
                                                                mu_material, false, st.name, observer);
          report.equilibrium_met = c.met;
          report.max_inertial_number = c.max_inertial_number;
          report.summary =
              cat("periodic isotropic consolidation to p = ", last.p, " Pa (target ", con->pressure, " Pa), ",
                  c.search.empty() ? cat("void ratio ", last.void_ratio) : c.search, "; ",
                  equilibrium_summary(c.equilibrium, con->equilibrium));
        } else if (const auto* tri = std::get_if<TriaxialStage>(&st.stage)) {
          ls.servo.inertial_number = tri->inertial_number;
          PeriodicLab<ExecSpace> lab(engine, ls);
          const homog::Sym6 s0 = homog::symmetric_part(lab.micro_state().stress);
          const double p_lat = tri->lateral_pressure > 0 ? tri->lateral_pressure : -0.5 * (s0[0] + s0[1]);
          require(p_lat > 0, "lab stage '", st.name,
                  "' (triaxial, periodic): the cell carries no lateral stress to hold; set lateral_pressure "
                  "> 0 or "
                  "consolidate first");
          const double p0 = std::max(lab.sample().pressure, p_lat);
          lab.settings().observe_every = static_cast<int>(every(tri->sample_every, ls.servo, p0));
          double worst = 0;
          const auto obs = [&](const PeriodicSample& p) {
            const homog::Sym6 s = homog::symmetric_part(p.stress);
            for (int d = 0; d < 2; ++d) worst = std::max(worst, std::fabs(s[d] + p_lat) / p_lat);
            observer(p);
          };
          const PeriodicPathResult res =
              lab.triaxial(p_lat, tri->axial_strain, 0.0, steps_for(ls.servo, tri->axial_strain, p0), obs);
          report.equilibrium_met = res.reached;
          report.max_inertial_number = res.max_inertial_number;
          const double ev = last.strain[0] + last.strain[1] + last.strain[2];
          report.summary =
              cat("periodic drained triaxial compression to eps_z = ", last.strain[2],
                  res.reached ? "" : " (target NOT reached)", ": q/p = ", last.p > 0 ? last.q / last.p : 0.0,
                  ", eps_v = ", ev, ", lateral stress ", p_lat, " Pa held within ", worst,
                  " (relative), max inertial number ", res.max_inertial_number, " (bound ",
                  tri->inertial_number, ")");
        } else if (const auto* sh = std::get_if<SimpleShearStage>(&st.stage)) {
          ls.servo.inertial_number = sh->inertial_number;
          PeriodicLab<ExecSpace> lab(engine, ls);
          const homog::Sym6 s0 = homog::symmetric_part(lab.micro_state().stress);
          const double pn = sh->normal_pressure > 0 ? sh->normal_pressure : -s0[1];
          require(
              pn > 0, "lab stage '", st.name,
              "' (simple_shear): the cell carries no normal stress sigma_yy to hold; set normal_pressure > 0 "
              "or consolidate first");
          const double p0 = std::max(lab.sample().pressure, pn);
          lab.settings().observe_every = static_cast<int>(every(sh->sample_every, ls.servo, p0));
          double worst = 0, tau = 0, gamma = 0;
          const auto obs = [&](const PeriodicSample& p) {
            const homog::Sym6 s = homog::symmetric_part(p.stress);
            worst = std::max(worst, std::fabs(s[1] + pn) / pn);
            tau = std::max(tau, std::fabs(s[5]));
            gamma = std::max(gamma, p.deformation[1]);
            observer(p);
          };
          const int64_t max_steps = steps_for(ls.servo, sh->shear_strain, p0);
          PeriodicPathResult res;
          if (sh->reverse) {
            res = lab.simple_shear_cycle(sh->shear_strain, pn, 0.0, max_steps, obs);
          } else {
            const double g0 = lab.sample().deformation[1];
            res = lab.run(
                dem::cell_control_simple_shear(1e300, pn), max_steps,
                [&](const PeriodicSample& p) { return p.deformation[1] - g0 >= sh->shear_strain; },
                "simple shear to " + std::to_string(sh->shear_strain), obs);
          }
          report.equilibrium_met = res.reached;
          report.max_inertial_number = res.max_inertial_number;
          report.summary =
              cat("periodic simple shear to F_xy = ", gamma, sh->reverse ? " and back" : "",
                  res.reached ? "" : " (target NOT reached)", " at sigma_yy = -", pn, " Pa (held within ",
                  worst, " relative): largest |sigma_xy| ", tau, " Pa (tau/sigma_n ", tau / pn,
                  "), max inertial number ", res.max_inertial_number, " (bound ", sh->inertial_number, ")");
        } else {
          throw Error(cat("lab stage '", st.name, "' (", st.type, "): not available in periodic runs"));
        }
      } catch (const dem::DemFailure& f) {
        out.failure(st.name, f.what(), elapsed());
        throw;
      }
      report.stage = st.name;
      report.steps = engine.steps() - steps0;
      report.sim_time = engine.time() - time0;
      report.wall_seconds = std::chrono::duration<double>(Clock::now() - w0).count();
      report.final_sample = last;
      engine.check_failure();
      out.stage_end(k, st, report, engine.save_state(), balance);
      write_resume(k + 1, stage_checkpoint_name(k, st));
      write_run_record(rec, dir);
    }
    current = "(end of run)";
    finish_lab_outputs(rec, recipe, series, dir);
    rec.stopped_stage.clear();
    rec.stopped_signal.clear();
    finish_run_record(rec, dir, "completed", elapsed());
  } catch (const Interrupted&) {
    throw;
  } catch (const dem::DemFailure&) {
    throw;  // the manifest already says "failed in stage ..." (LabRunOutputs::failure)
  } catch (const std::exception& e) {
    record_failed_run(rec, dir, current, e, elapsed());
    throw;
  }
  return rec;
}

#define GRAINLAB_PERIODIC_RUN_INSTANTIATE(Space) \
  template LabRunRecord run_periodic_recipe<Space>(const LabRecipe&, const std::string&, bool, bool);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_PERIODIC_RUN_INSTANTIATE)
#undef GRAINLAB_PERIODIC_RUN_INSTANTIATE

}  // namespace lab
}  // namespace grainlab
