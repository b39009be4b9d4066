/// \file LabRun.cpp
/// \brief The wall-bounded recipe runs (host/app/lab/LabRun.hpp), compiled once per enabled
///        backend.
#include "host/app/lab/LabRun.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "host/app/lab/LabPlots.hpp"
#include "host/app/lab/LabRunOutputs.hpp"
#include "host/app/lab/PeriodicRun.hpp"
#include "host/app/lab/TimeSeries.hpp"
#include "host/common/Error.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemRun.hpp"
#include "host/dem/DemSnapshot.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/homog/MaterialRows.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "host/lab/LabSession.hpp"
#include "host/lab/TriaxialSummary.hpp"

namespace grainlab {
namespace lab {

namespace {

/// \brief Centre of a session's wall box [m].
template <class Session>
Vec3d box_centre(const Session& s) {
  Vec3d c{0, 0, 0};
  for (int a = 0; a < 3; ++a)
    c[a] = 0.5 * (s.engine().wall_position(s.box().lo[a])[a] + s.engine().wall_position(s.box().hi[a])[a]);
  return c;
}

}  // namespace

template <class ExecSpace>
LabRunRecord run_lab_recipe(const LabRecipe& recipe, const LabRunOptions& options) {
  if (recipe.periodic) return run_periodic_recipe<ExecSpace>(recipe, options.directory, options.progress);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const std::string dir = options.directory;
  LabRunRecord rec = begin_lab_run(recipe, dir);

  dem::DemCheckpoint start;
  const std::vector<morphology::LevelSetGrain> morph =
      recipe_morphologies(recipe, recipe.start.empty() ? nullptr : &start);
  std::unique_ptr<LabSession<ExecSpace>> session;
  size_t first = 0;
  if (!recipe.start.empty()) {
    session = std::make_unique<LabSession<ExecSpace>>(morph, start.state);
  } else {
    LabInputs in;
    in.morphologies = morph;
    in.material = recipe.material;
    in.seed = recipe.seed;
    in.config = recipe.engine;
    session = std::make_unique<LabSession<ExecSpace>>(in, recipe.stages[0].stage, recipe.stages[0].name);
  }
  auto& engine = session->engine();
  rec.grains = engine.n_grains();
  rec.dt = engine.dt();

  TimeSeries series(lab_timeseries_columns());
  io::MaterialDataSet data = lab_run_material_data(recipe);
  Vec3d reference{0, 0, 0};  // box at the start of the first loading stage (material-data strain)
  bool have_reference = false;
  LabRunOutputs<dem::DemEngine<ExecSpace>> out(recipe, dir, engine, morph, rec, series, data);

  for (size_t k = first; k < recipe.stages.size(); ++k) {
    const StageRecipe& st = recipe.stages[k];
    const bool prep = is_preparation(st.stage);
    if (!prep && !have_reference) {
      reference = session->measure().length;
      have_reference = true;
    }
    const dem::BoxState b0 = session->measure();
    homog::RegionSet whole = homog::regions_whole_specimens(engine, {b0.volume});
    whole.cells = {homog::specimen_wall_box(engine, 0)};
    homog::Homogenizer<ExecSpace> homog(engine, whole);
    io::Trajectory* traj = nullptr;
    if (!prep && recipe.output.material_data) {
      traj = &data.add_trajectory(st.name, {}, {{"stage", st.type}});
      homog.set_reference(engine);  // kinematic strain and curvature (gam_*, kap_*) since the stage start
    }
    int64_t last_step = -1;
    StageEnergyBalance balance;
    balance.start(engine.energies()[0]);
    const auto observer = [&](const LabSample& s) {
      if (s.step == last_step) return;  // the final sample repeats the last periodic one
      last_step = s.step;
      const dem::BoxState b = session->measure();
      homog.set_region_geometry(0, b.volume, box_centre(*session));
      const homog::MicroState m = homog.compute(engine)[0];
      const dem::DemEnergyReport e = engine.energies()[0];
      balance.add(s.box, m.stress_sym);
      series.append(st.name, lab_timeseries_row(s, m, e, balance));
      if (traj) {
        const Vec3d eps = dem::boundary_strain(s.box, reference);
        const std::vector<double> row = homog::dem_material_row(m, {eps[0], eps[1], eps[2], 0.0, 0.0, 0.0});
        traj->values.insert(traj->values.end(), row.begin(), row.end());
      }
      out.interval_snapshot(st.name, s.step);
    };
    StageReport report;
    try {
      report = session->run(st.stage, st.name, observer, options.progress);
    } catch (const dem::DemFailure& f) {
      out.failure(st.name, f.what(), std::chrono::duration<double>(Clock::now() - t0).count());
      throw;
    } catch (const IoError& e) {
      out.io_failure(st.name, e.what(), std::chrono::duration<double>(Clock::now() - t0).count());
      throw;
    }
    engine.check_failure();
    try {
      out.stage_end(k, st, report, session->save_state(), balance);
    } catch (const IoError& e) {
      out.io_failure(st.name, e.what(), std::chrono::duration<double>(Clock::now() - t0).count());
      throw;
    }
  }
  try {
    finish_lab_outputs(rec, recipe, series, dir);
  } catch (const IoError& e) {
    out.io_failure(recipe.stages.back().name, e.what(), std::chrono::duration<double>(Clock::now() - t0).count());
    throw;
  }
  finish_run_record(rec, dir, "completed", std::chrono::duration<double>(Clock::now() - t0).count());
  return rec;
}

#define GRAINLAB_LAB_RUN_INSTANTIATE(Space) \
  template LabRunRecord run_lab_recipe<Space>(const LabRecipe&, const LabRunOptions&);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_LAB_RUN_INSTANTIATE)
#undef GRAINLAB_LAB_RUN_INSTANTIATE

}  // namespace lab
}  // namespace grainlab
