/// \file NodeContacts.cpp
/// \brief HDF5 file of per-node contact records.
#include "host/homog/NodeContacts.hpp"

#include "host/io/AtomicFile.hpp"
#include "host/io/Hdf5.hpp"

namespace grainlab {
namespace homog {

void write_node_contacts(const std::string& path, const HostNodeContacts& c, int64_t step, double time) {
  const hsize_t n = c.size(), np = c.first.size();
  const auto i32 = [](const std::vector<int>& v) { return std::vector<int32_t>(v.begin(), v.end()); };
  io::AtomicFile out(path);
  {
    io::h5::Location root = io::h5::create_file(out.temp_path());
    io::h5::write_schema(root, "grainlab-node-contacts", 1);
    root.write_attr("step", step);
    root.write_attr("time", time);
    io::h5::Location g = root.create_group("node_contacts");
    g.write("pair", i32(c.pair), {n});
    g.write("node", i32(c.node), {n});
    g.write("node_first", i32(c.node_first), {n});
    g.write("point", c.point, {n, 3});
    g.write("normal", c.normal, {n, 3});
    g.write("force", c.force, {n, 3});
    g.write("normal_force", c.normal_force, {n});
    g.write("tangential_force", c.tangential_force, {n, 3});
    g.write("sliding", i32(c.sliding), {n});
    g.write("mobilized_friction", c.mobilized, {n});
    io::h5::Location p = root.create_group("pairs");
    p.write("first", i32(c.first), {np});
    p.write("second", i32(c.second), {np});
    p.write("node_offset", c.node_offset, {np + 1});
    p.write("force", c.pair_force, {np, 3});
    p.write("damping_force", c.damping_force, {np, 3});
    p.write("engine_node_count", i32(c.engine_node_count), {np});
    root.close();
  }
  out.commit();
}

}  // namespace homog
}  // namespace grainlab
