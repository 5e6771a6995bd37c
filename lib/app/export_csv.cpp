#include "app/export_csv.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "format/file_io.hpp"
#include "format/safe_write.hpp"
#include "step/contact_depth.hpp"
#include "step/weibull_strength.hpp"

namespace breccia {

namespace {

/// Buffered CSV writer; to_chars is locale-independent and round-trips. The
/// file appears whole at close() or not at all (format/safe_write.hpp).
class Csv {
 public:
  Csv(const std::string& path, const char* header) : f_(path) {
    line_ = header;
    end_row();
  }
  Csv& operator<<(double v) {
    sep();
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, v);
    line_.append(b, r.ptr);
    return *this;
  }
  Csv& operator<<(std::int64_t v) {
    sep();
    line_ += std::to_string(v);
    return *this;
  }
  Csv& operator<<(std::int32_t v) { return *this << static_cast<std::int64_t>(v); }
  Csv& operator<<(const char* s) {
    sep();
    line_ += s;
    return *this;
  }
  void end_row() {
    line_ += '\n';
    f_.write(line_);
    line_.clear();
    first_ = true;
  }
  void close() { f_.commit(); }

 private:
  void sep() {
    if (!first_) line_ += ',';
    first_ = false;
  }
  AtomicFile f_;
  std::string line_;
  bool first_ = true;
};

}  // namespace

const char* break_mode_name(BreakMode m) {
  switch (m) {
    case BreakMode::none: return "intact";
    case BreakMode::tension: return "tension";
    case BreakMode::compression: return "compression";
    case BreakMode::shear: return "shear";
  }
  return "unknown";
}

const char* breaks_csv_header() {
  return "step,time_s,bond,base,body_i,body_j,mode,sigma_tension_pa,sigma_compression_pa,tau_pa,sigma_n_pa";
}

void write_breaks_csv(const World& w, const std::string& path) {
  Csv c(path, breaks_csv_header());
  for (const BreakEvent& e : w.breaks) {
    c << e.step << e.time << e.bond << e.base << e.i << e.j << break_mode_name(e.mode) << e.sigma_tension
      << e.sigma_compression << e.tau << e.sigma_n;
    c.end_row();
  }
  c.close();
}

std::vector<std::string> export_csv(const World& w, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw FileError(dir + ": cannot create directory: " + ec.message());
  std::vector<std::string> out;
  const Bodies& b = w.bodies;
  {
    out.push_back(dir + "/bodies.csv");
    Csv c(out.back(),
          "id,base,x_m,y_m,theta_rad,vx_m_s,vy_m_s,w_rad_s,fx_N,fy_N,torque_N_m,mass_kg,area_m2,material");
    for (std::size_t i = 0; i < b.size(); ++i) {
      c << static_cast<std::int64_t>(i) << b.base[i] << b.x[i] << b.y[i] << b.theta[i] << b.vx[i] << b.vy[i]
        << b.w[i] << b.fx[i] << b.fy[i] << b.tq[i] << b.mass[i] << b.area[i] << b.material[i];
      c.end_row();
    }
    c.close();
  }
  {
    out.push_back(dir + "/contacts.csv");
    Csv c(out.back(), "i,j,fn_N,ft_N,nx,ny,px_m,py_m,depth_m,area_m2");
    const Contacts& k = w.contacts;
    for (std::size_t m = 0; m < k.size(); ++m) {
      c << k.i[m] << k.j[m] << k.fn[m] << k.ft[m] << k.nx[m] << k.ny[m] << k.px[m] << k.py[m]
        << contact_depth(k, b, w.config.law, m) << k.area[m];
      c.end_row();
    }
    c.close();
  }
  {
    out.push_back(dir + "/wall_contacts.csv");
    Csv c(out.back(), "wall,body,fn_N,ft_N,nx,ny,px_m,py_m,depth_m,area_m2");
    const WallContacts& k = w.wall_contacts;
    for (std::size_t m = 0; m < k.size(); ++m) {
      c << k.wall[m] << k.body[m] << k.fn[m] << k.ft[m] << k.nx[m] << k.ny[m] << k.px[m] << k.py[m] << k.depth[m]
        << k.area[m];
      c.end_row();
    }
    c.close();
  }
  {
    out.push_back(dir + "/bonds.csv");
    Csv c(out.back(),
          "id,i,j,base,intact,mode,x_m,y_m,length_m,kn_N_m,ks_N_m,kr_N_m_rad,fn_N,fs_N,moment_N_m,strength,"
          "sigma_t_pa,sigma_c_pa,cohesion_pa,mu_b,strength_factor");
    const Bonds& d = w.bonds;
    const std::vector<double> factor = strength_factors(w);
    for (std::size_t k = 0; k < d.size(); ++k) {
      // The anchor in the world frame, from body i (the bond's midpoint at bonding).
      const std::int32_t i = d.i[k];
      const Vec2 p = Vec2{b.x[i], b.y[i]} + rotate(Rot{b.qc[i], b.qs[i]}, Vec2{d.aix[k], d.aiy[k]});
      c << static_cast<std::int64_t>(k) << d.i[k] << d.j[k] << d.base[k]
        << static_cast<std::int64_t>(d.intact(k) ? 1 : 0) << break_mode_name(static_cast<BreakMode>(d.mode[k]))
        << p.x << p.y << d.length[k] << d.kn[k] << d.ks[k] << d.kr[k] << d.fn[k] << d.fs[k] << d.moment[k]
        << d.strength[k];
      // The bond's own strengths (with a strength law, each its own entry).
      const BondStrength& st = w.bond_strengths[static_cast<std::size_t>(d.strength[k])];
      c << st.sigma_t << st.sigma_c << st.cohesion << st.mu_b << factor[k];
      c.end_row();
    }
    c.close();
  }
  out.push_back(dir + "/breaks.csv");
  write_breaks_csv(w, out.back());
  return out;
}

}  // namespace breccia
