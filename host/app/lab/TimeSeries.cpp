#include "host/app/lab/TimeSeries.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "host/common/Error.hpp"
#include "host/common/Version.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/Hdf5.hpp"

namespace grainlab {
namespace lab {

TimeSeries::TimeSeries(std::vector<std::string> columns) : columns_(std::move(columns)) {
  require(!columns_.empty(), "TimeSeries: no columns");
}

void TimeSeries::append(const std::string& stage, const std::vector<double>& row) {
  require(row.size() == columns_.size(), "TimeSeries: row of ", row.size(), " values for ", columns_.size(),
          " columns");
  int64_t s = -1;
  for (size_t k = 0; k < stages_.size(); ++k)
    if (stages_[k] == stage) s = static_cast<int64_t>(k);
  if (s < 0) {
    stages_.push_back(stage);
    s = static_cast<int64_t>(stages_.size()) - 1;
  }
  stage_of_row_.push_back(s);
  data_.insert(data_.end(), row.begin(), row.end());
}

int TimeSeries::column(const std::string& name) const {
  for (size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c] == name) return static_cast<int>(c);
  throw Error(cat("time series has no column '", name, "'"));
}

std::vector<double> TimeSeries::values(const std::string& name, const std::string& stage) const {
  const int c = column(name);
  std::vector<double> out;
  for (size_t r = 0; r < rows(); ++r)
    if (stage.empty() || stages_[static_cast<size_t>(stage_of_row_[r])] == stage)
      out.push_back(data_[r * columns_.size() + static_cast<size_t>(c)]);
  return out;
}

void TimeSeries::write_csv(const std::string& path) const {
  std::ostringstream os;
  os << "stage";
  for (const std::string& c : columns_) os << "," << c;
  os << "\n";
  char buf[32];
  for (size_t r = 0; r < rows(); ++r) {
    os << stages_[static_cast<size_t>(stage_of_row_[r])];
    for (size_t c = 0; c < columns_.size(); ++c) {
      std::snprintf(buf, sizeof buf, "%.17g", data_[r * columns_.size() + c]);
      os << "," << buf;
    }
    os << "\n";
  }
  io::write_text_file_atomic(path, os.str());
}

void TimeSeries::write_hdf5(const std::string& path) const {
  io::AtomicFile out(path);
  {
    io::h5::Location root = io::h5::create_file(out.temp_path());
    io::h5::write_schema(root, kTimeSeriesFormat, kTimeSeriesVersion);
    root.write_attr("created_by", "grainlab " + version());
    root.write_attr("rows", static_cast<int64_t>(rows()));
    root.write_attr("columns", static_cast<int64_t>(columns_.size()));
    root.write<double>("values", data_,
                       {static_cast<hsize_t>(rows()), static_cast<hsize_t>(columns_.size())});
    root.write<int64_t>("stage_index", stage_of_row_, {static_cast<hsize_t>(rows())});
    io::h5::write_strings(root, "column_names", columns_);
    io::h5::write_strings(root, "stage_names", stages_);
    root.write_attr("stages", static_cast<int64_t>(stages_.size()));
    root.close();
  }
  out.commit();
}

TimeSeries TimeSeries::read_hdf5(const std::string& path) {
  const io::h5::Location root = io::h5::open_file(path);
  io::h5::check_schema(root, kTimeSeriesFormat, kTimeSeriesVersion);
  const int64_t ncol = root.read_attr_int("columns"), nst = root.read_attr_int("stages");
  TimeSeries t(io::h5::read_strings(root, "column_names", ncol));
  t.stages_ = io::h5::read_strings(root, "stage_names", nst);
  t.data_ = root.read<double>("values");
  t.stage_of_row_ = root.read<int64_t>("stage_index");
  require(t.data_.size() == t.stage_of_row_.size() * t.columns_.size(), "time series '", path,
          "': values do not match rows x columns");
  return t;
}

void TimeSeries::truncate(size_t n) {
  require(n <= rows(), "TimeSeries: cannot keep ", n, " of ", rows(), " rows");
  stage_of_row_.resize(n);
  data_.resize(n * columns_.size());
  size_t used = 0;
  for (int64_t s : stage_of_row_) used = std::max(used, static_cast<size_t>(s) + 1);
  stages_.resize(used);
}

}  // namespace lab
}  // namespace grainlab
