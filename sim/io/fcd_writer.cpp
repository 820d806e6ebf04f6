// FCD XML: x, y of the front bumper, SUMO angle (degrees, 0 = north, clockwise), lane position.
#include "sim/io/fcd_writer.hpp"

#include <cmath>
#include <cstdio>

namespace fastsim {

FcdWriter::FcdWriter(const std::string& path) : file_(std::make_unique<AtomicFile>(path)) {
  file_->stream() << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fcd-export>\n";
}

void FcdWriter::write_step(const World& w, double step_time_s) {
  std::ostream& out = file_->stream();
  char buf[320];
  std::snprintf(buf, sizeof buf, "    <timestep time=\"%.2f\">\n", step_time_s);
  out << buf;
  for (int i = 0; i < w.capacity; ++i) {
    if (!w.alive[i]) continue;
    double heading = 0.0;
    const Point p = w.net.position_at(w.lane[i], w.pos_m[i], &heading);
    double angle = 90.0 - heading * 180.0 / 3.141592653589793;
    angle = std::fmod(angle + 360.0, 360.0);
    std::snprintf(buf, sizeof buf,
                  "        <vehicle id=\"%d\" x=\"%.2f\" y=\"%.2f\" angle=\"%.2f\" type=\"%s\" speed=\"%.2f\" "
                  "pos=\"%.2f\" lane=\"%s\" slope=\"0.00\"/>\n",
                  w.trip[i], p.x, p.y, angle, w.type_of(i).id.c_str(), w.speed_mps[i], w.pos_m[i],
                  w.net.lanes[w.lane[i]].id.c_str());
    out << buf;
  }
  out << "    </timestep>\n";
}

void FcdWriter::finish() {
  file_->stream() << "</fcd-export>\n";
  file_->commit();
}

}  // namespace fastsim
