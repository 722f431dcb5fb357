#include "neatpilot/host/episode/telemetry_csv.hpp"

#include <cmath>
#include <stdexcept>

namespace host {

const char* telemetryCsvHeader() {
  return "time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,roll_deg,pitch_deg,yaw_deg,p_radps,q_radps,r_"
         "radps,"
         "imu_ax_mps2,imu_ay_mps2,imu_az_mps2,imu_gx_radps,imu_gy_radps,imu_gz_radps,"
         "roll_us,pitch_us,yaw_us,throttle_us,aux1_high,m1,m2,m3,m4,armed,fc_mode,"
         "fc_roll_deg,fc_pitch_deg,fc_altitude_m,target_x_m,target_y_m,target_z_m\n";
}

void writeTelemetryCsvRow(std::ostream& out, const hil::TelemetryRow& r) {
  const auto v = [&](const sim::Vec3& x) { out << x.x() << ',' << x.y() << ',' << x.z() << ','; };
  out << r.time_s << ',';
  v(r.position_m);
  v(r.velocity_mps);
  out << r.roll_deg << ',' << r.pitch_deg << ',' << r.yaw_deg << ',';
  v(r.rates_radps);
  v(r.imu_acc_mps2);
  v(r.imu_gyro_radps);
  out << r.sticks.roll_us << ',' << r.sticks.pitch_us << ',' << r.sticks.yaw_us << ','
      << r.sticks.throttle_us << ',' << (r.aux1_high ? 1 : 0) << ',' << r.motors[0] << ','
      << r.motors[1] << ',' << r.motors[2] << ',' << r.motors[3] << ',' << (r.armed ? 1 : 0) << ','
      << hil::fcModeName(r.mode);
  // an estimate the FC has not reported is an empty field
  for (const double x : {r.fc_roll_deg, r.fc_pitch_deg, r.fc_altitude_m}) {
    out << ',';
    if (!std::isnan(x)) out << x;
  }
  out << ',' << r.target_m.x() << ',' << r.target_m.y() << ',' << r.target_m.z() << '\n';
}

TelemetryCsv::TelemetryCsv(const std::string& path) : out_(path), path_(path) {
  if (!out_) throw std::runtime_error(path + ": cannot create the telemetry file");
  out_ << telemetryCsvHeader();
}

void TelemetryCsv::record(const hil::TelemetryRow& r) {
  writeTelemetryCsvRow(out_, r);
  // a tenth of a second at most is lost when the flight is cut short
  if (++rows_ % 10 == 0) out_.flush();
}

void TelemetryCsv::finish() {
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": writing the telemetry failed");
}

}  // namespace host
