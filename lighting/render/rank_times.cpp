#include "lighting/render/rank_times.h"

#include <stdexcept>

namespace lighting {

nlohmann::json rankTimes(const framework::Comm& comm, int threads, double prepareSeconds,
                         double renderSeconds, double commSeconds,
                         const std::vector<std::pair<std::string, double>>& phases) {
  std::vector<double> mine{static_cast<double>(threads), prepareSeconds, renderSeconds, commSeconds};
  for (const auto& phase : phases) mine.push_back(phase.second);
  framework::ByteWriter out;
  out.putVector(mine);
  std::vector<framework::Bytes> all = comm.gather(out.bytes());
  if (!comm.isRoot()) return nullptr;
  nlohmann::json ranks = nlohmann::json::array();
  for (std::size_t r = 0; r < all.size(); ++r) {
    framework::ByteReader in(all[r]);
    const std::vector<double> v = in.getVector<double>();
    if (v.size() != mine.size()) throw std::runtime_error("rank " + std::to_string(r) + " sent other times");
    nlohmann::json entry = {{"rank", r},
                            {"threads", static_cast<int>(v[0])},
                            {"prepare_s", v[1]},
                            {"render_s", v[2]},
                            {"total_s", v[1] + v[2]},
                            {"comm_s", v[3]}};
    for (std::size_t k = 0; k < phases.size(); ++k) entry[phases[k].first] = v[4 + k];
    ranks.push_back(entry);
  }
  return ranks;
}

}  // namespace lighting
