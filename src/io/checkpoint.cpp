#include "io/checkpoint.hpp"

#include <fmt/format.h>

#include <cstring>
#include <fstream>

#include "core/archive.hpp"
#include "core/errors.hpp"
#include "flume/oil.hpp"
#include "flume/simulation.hpp"
#include "io/files.hpp"

namespace boomsph {

namespace {
// version 05: the components write their own state (version 04 and earlier cannot be resumed);
// 06: the bodies' accelerations and the boom's force impulses; 07: the boom's speed-rise start
// after its impulses, in every case, and the current's controller and oil sink; 08: the open top's
// counts (domain.top); 09: the spray outlet's, over the top and behind the flap (wavemaker.back); 10: the inlet's owed mass;
// 11: each particle's smoothing length ([[refine]]; empty without); 12: the refine boxes' role
// counts (RefineRoles)
constexpr char kMagic[8] = {'B', 'S', 'P', 'H', 'C', 'K', '1', '2'};
}  // namespace

void write_checkpoint(const std::string& dir, const Simulation& sim, const OilTracker& oil, const RunState& st,
                      double wall_now) {
  ArchiveWriter w;
  w.buf.append(kMagic, 8);
  sim.save(w);
  oil.save(w);
  w.pod(st.next_output);
  w.pod(st.output_index);
  w.pod<std::uint64_t>(st.pvd.size());
  for (const auto& [t, f] : st.pvd) w.pod(t), w.str(f);
  w.pod<std::uint64_t>(st.csv_rows.size());
  w.pod(wall_now);
  w.vec(st.pictures_done);
  write_file_atomic(dir + "/checkpoint.bin", w.buf);
}

void read_checkpoint(const std::string& dir, Simulation& sim, OilTracker& oil, RunState& st) {
  const std::string path = dir + "/checkpoint.bin";
  std::string buf;
  try {
    buf = read_file(path);
  } catch (const IoError&) {
    throw IoError(fmt::format("{}: no checkpoint to resume from", path));
  }
  if (buf.size() < 8 || std::memcmp(buf.data(), kMagic, 7) != 0)
    throw IoError(fmt::format("{}: not a boomsph checkpoint", path));
  if (std::memcmp(buf.data(), kMagic, 8) != 0)
    throw IoError(fmt::format("{}: written by another version of boomsph (format {}, this one reads {}); rerun the "
                              "case, or resume it with the version that wrote it",
                              path, std::string(buf.data() + 6, 2), std::string(kMagic + 6, 2)));
  ArchiveReader r{buf, 8};
  std::uint64_t rows = 0;
  try {
    sim.load(r);
    oil.load(r);
    st.next_output = r.pod<double>();
    st.output_index = r.pod<long>();
    const auto np = r.pod<std::uint64_t>();
    st.pvd.clear();
    for (std::uint64_t k = 0; k < np; ++k) {
      const double tt = r.pod<double>();
      st.pvd.emplace_back(tt, r.str());
    }
    rows = r.pod<std::uint64_t>();
    st.wall_before = r.pod<double>();
    st.pictures_done = r.vec<double>();
  } catch (const ArchiveError& e) {
    throw IoError(fmt::format("{}: checkpoint cannot be read: {}", path, e.what()));
  }
  st.steps_before = sim.steps();
  // keep exactly the rows that were written when the checkpoint was taken
  std::ifstream csv(dir + "/timeseries.csv");
  std::string line;
  st.csv_rows.clear();
  std::getline(csv, line);  // header
  while (st.csv_rows.size() < rows && std::getline(csv, line)) st.csv_rows.push_back(line);
  if (st.csv_rows.size() != rows)
    throw IoError(fmt::format("{}/timeseries.csv: has fewer rows than the checkpoint records", dir));
}

}  // namespace boomsph
