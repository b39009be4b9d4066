/// \file CampaignOutputs.cpp
/// \brief The result files of a campaign (see CampaignOutputs.hpp).
#include "host/app/lab/CampaignOutputs.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "host/common/Error.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/viz/Plot2D.hpp"

namespace grainlab {
namespace lab {
namespace {

/// The final-state columns of the summary, in summary.csv order.
const std::vector<std::string>& final_columns() {
  static const std::vector<std::string> c = {"eps_xx", "eps_yy", "eps_zz", "eps_yz", "eps_xz", "eps_xy",
                                             "eps_v",  "eps_q",  "p",      "q",      "void_ratio", "coordination"};
  return c;
}

int column(const std::string& name) {
  const auto& c = campaign_columns();
  const auto it = std::find(c.begin(), c.end(), name);
  require(it != c.end(), "campaign column '", name, "' does not exist");
  return static_cast<int>(it - c.begin());
}

std::vector<double> values(const SpecimenSeries& s, const std::string& name, double scale = 1.0) {
  const size_t nc = campaign_columns().size(), c = static_cast<size_t>(column(name));
  std::vector<double> out(s.rows());
  for (size_t r = 0; r < out.size(); ++r) out[r] = scale * s.values[r * nc + c];
  return out;
}

std::string g17(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

nlohmann::json specimen_summary(const SpecimenSeries& s) {
  nlohmann::json j;
  j["name"] = s.name;
  j["path"] = s.path;
  j["base"] = s.base;
  j["batch"] = s.batch;
  j["trajectory_id"] = s.trajectory_id;
  j["status"] = s.status;
  j["rows"] = s.rows();
  nlohmann::json settle = nlohmann::json::object();  // settle segments: how each ended
  for (const auto& kv : s.attributes)
    if (kv.first.rfind("settle_segment_", 0) == 0) settle[kv.first.substr(15)] = kv.second;
  if (!settle.empty()) j["settle"] = settle;
  if (s.rows() == 0) return j;
  const size_t nc = campaign_columns().size(), last = (s.rows() - 1) * nc;
  j["steps"] = static_cast<int64_t>(s.values[last + column("step")]);
  j["time"] = s.values[last + column("time")];
  nlohmann::json fin;
  for (const std::string& c : final_columns()) fin[c] = s.values[last + column(c)];
  j["final"] = fin;
  const std::vector<double> q = values(s, "q"), p = values(s, "p");
  const size_t k = static_cast<size_t>(std::max_element(q.begin(), q.end()) - q.begin());
  j["peak_q"] = q[k];
  j["p_at_peak_q"] = p[k];
  return j;
}

std::vector<std::string> write_campaign_outputs(const std::string& dir, const CampaignSeries& series,
                                                const CampaignOutputOptions& o) {
  std::vector<std::string> written;
  write_campaign_series(dir + "/timeseries.h5", series);
  written.push_back("timeseries.h5");
  {
    const auto& cols = campaign_columns();
    std::ostringstream os;
    os << "specimen";
    for (const std::string& c : cols) os << "," << c;
    os << "\n";
    for (const SpecimenSeries& s : series.specimens)
      for (size_t r = 0; r < s.rows(); ++r) {
        os << s.name;
        for (size_t c = 0; c < cols.size(); ++c) os << "," << g17(s.values[r * cols.size() + c]);
        os << "\n";
      }
    io::write_text_file_atomic(dir + "/timeseries.csv", os.str());
    written.push_back("timeseries.csv");
  }
  nlohmann::json all = nlohmann::json::array();
  {
    std::ostringstream os;
    os << "specimen,path,base,batch,trajectory_id,status,rows,steps,time";
    for (const std::string& c : final_columns()) os << "," << c;
    os << ",peak_q,p_at_peak_q\n";
    for (const SpecimenSeries& s : series.specimens) {
      const nlohmann::json j = specimen_summary(s);
      all.push_back(j);
      os << s.name << "," << s.path << "," << s.base << "," << s.batch << "," << s.trajectory_id << "," << s.status
         << "," << s.rows();
      if (s.rows() == 0) {
        os << "\n";
        continue;
      }
      os << "," << j["steps"].get<int64_t>() << "," << g17(j["time"].get<double>());
      for (const std::string& c : final_columns()) os << "," << g17(j["final"][c].get<double>());
      os << "," << g17(j["peak_q"].get<double>()) << "," << g17(j["p_at_peak_q"].get<double>()) << "\n";
    }
    io::write_text_file_atomic(dir + "/summary.csv", os.str());
    io::write_text_file_atomic(dir + "/summary.json", all.dump(2) + "\n");
    written.push_back("summary.csv");
    written.push_back("summary.json");
  }
  if (o.material_data && !series.material_columns.empty()) {
    io::MaterialDataSet ds;
    ds.columns = series.material_columns;
    ds.provenance = o.provenance;
    for (const SpecimenSeries& s : series.specimens) {
      io::Attributes a = {{"trajectory_id", std::to_string(s.trajectory_id)},
                          {"path", s.path},
                          {"base", std::to_string(s.base)},
                          {"batch", std::to_string(s.batch)},
                          {"status", s.status}};
      a.insert(a.end(), s.attributes.begin(), s.attributes.end());
      ds.add_trajectory(s.name, s.material, a);
    }
    io::write_material_dataset(dir + "/material_data.h5", ds);
    written.push_back("material_data.h5");
  }
  if (o.plots && !series.specimens.empty()) {
    io::ensure_directory(dir + "/plots");
    // One colour per path; legends only for a few specimens.
    const bool legend = series.specimens.size() <= 10;
    std::vector<viz::PlotSeries> path, dev, vol;
    int k = 0;
    for (const SpecimenSeries& s : series.specimens) {
      if (s.rows() == 0) continue;
      const std::string label = legend ? s.name : "";
      const auto color = viz::plot_color(k++);
      const std::vector<double> eq = values(s, "eps_q", 100.0);
      path.push_back({label, values(s, "p", 1e-3), values(s, "q", 1e-3), color});
      dev.push_back({label, eq, values(s, "q", 1e-3), color});
      vol.push_back({label, eq, values(s, "eps_v", 100.0), color});
    }
    const viz::PlotOptions base{"", "", "", false, false, 800, 560};
    const auto plot = [&](const std::string& name, const std::vector<viz::PlotSeries>& curves, const std::string& title,
                          const std::string& x, const std::string& y) {
      viz::PlotOptions p = base;
      p.title = title;
      p.x_label = x;
      p.y_label = y;
      viz::write_line_plot(dir + "/plots/" + name, curves, p);
      written.push_back("plots/" + name);
    };
    if (!path.empty()) {
      plot("stress_path.png", path, "Stress paths", "p [kPa]", "q [kPa]");
      plot("deviatoric_response.png", dev, "Deviatoric response", "deviatoric strain eps_q [%]", "q [kPa]");
      plot("volumetric_strain.png", vol, "Volumetric strain", "deviatoric strain eps_q [%]",
           "volumetric strain eps_v [%] (dilation +)");
    }
  }
  return written;
}

}  // namespace lab
}  // namespace grainlab
