#include "engine/telemetry.hpp"

#include <charconv>

namespace octosim::engine {

std::vector<std::string> telemetry_columns(bool with_estimates) {
  std::vector<std::string> c = {"t",       "x",    "y",      "z",    "dx",  "dy",  "dz",  "phi",   "theta",
                                "psi",     "dphi", "dtheta", "dpsi", "x_d", "y_d", "z_d", "psi_d", "phi_d",
                                "theta_d", "u1",   "u2",     "u3",   "u4",  "u5",  "u6",  "F1",    "F2",
                                "F3",      "F4",   "F5",     "F6",   "F7",  "F8",  "W1",  "W2",    "W3",
                                "d1",      "d2",   "d3",     "m",    "Ix",  "Iy",  "Iz"};
  if (with_estimates)
    for (const char* axis : {"x", "y", "z", "phi", "theta", "psi"})
      for (const char* what : {"s_", "Fhat_", "ghat_"}) c.push_back(std::string(what) + axis);
  return c;
}

std::string csv_header(bool with_estimates) {
  std::string h;
  for (const auto& c : telemetry_columns(with_estimates)) h += (h.empty() ? "" : ",") + c;
  return h + "\n";
}

void append_csv_row(std::string& out, const TelemetryRow& r) {
  char buf[32];
  for (int i = 0; i < r.size; ++i) {
    if (i) out += ',';
    auto res = std::to_chars(buf, buf + sizeof buf, r.v[i]);
    out.append(buf, res.ptr);
  }
  out += '\n';
}

}  // namespace octosim::engine
