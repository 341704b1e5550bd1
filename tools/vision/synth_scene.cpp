#include "synth_scene.hpp"

#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace vision::synth {

cv::Mat load_texture(const std::string& name) {
  cv::Mat img = cv::imread("/usr/share/doc/opencv-doc/examples/data/" + name, cv::IMREAD_GRAYSCALE);
  if (img.empty()) return img;
  cv::Mat f;
  img.convertTo(f, CV_32F);
  return f;
}

namespace {

Quad make_quad(const Eigen::Vector3d& o, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double su, double sv,
               int tex, double texel) {
  Quad q;
  q.origin = o; q.u = u; q.v = v; q.su_m = su; q.sv_m = sv; q.texture = tex; q.texel_m = texel;
  return q;
}

int mirror(int i, int n) {
  const int p = 2 * n;
  i %= p;
  if (i < 0) i += p;
  return i < n ? i : p - 1 - i;
}

float sample(const cv::Mat& t, double px, double py) {
  const int x0 = static_cast<int>(std::floor(px)), y0 = static_cast<int>(std::floor(py));
  const float fx = static_cast<float>(px - x0), fy = static_cast<float>(py - y0);
  const int xa = mirror(x0, t.cols), xb = mirror(x0 + 1, t.cols), ya = mirror(y0, t.rows), yb = mirror(y0 + 1, t.rows);
  const float a = t.at<float>(ya, xa), b = t.at<float>(ya, xb), c = t.at<float>(yb, xa), d = t.at<float>(yb, xb);
  return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
}

bool trace(const Scene& s, const Eigen::Vector3d& o, const Eigen::Vector3d& dir, float& value) {
  double best_t = 1e30;
  int best = -1;
  double bu = 0, bv = 0;
  for (std::size_t k = 0; k < s.quads.size(); ++k) {
    const Quad& q = s.quads[k];
    const Eigen::Vector3d n = q.u.cross(q.v);
    const double den = n.dot(dir);
    if (std::fabs(den) < 1e-12) continue;
    const double t = n.dot(q.origin - o) / den;
    if (t <= 1e-6 || t >= best_t) continue;
    const Eigen::Vector3d p = o + t * dir - q.origin;
    const double a = p.dot(q.u), b = p.dot(q.v);
    if (a < 0 || a > q.su_m || b < 0 || b > q.sv_m) continue;
    if (q.has_hole && a > q.hu0 && a < q.hu1 && b > q.hv0 && b < q.hv1) continue;
    best_t = t; best = static_cast<int>(k); bu = a; bv = b;
  }
  if (best < 0) { value = 0; return false; }
  const Quad& q = s.quads[static_cast<std::size_t>(best)];
  value = sample(s.textures[static_cast<std::size_t>(q.texture)], bu / q.texel_m, bv / q.texel_m);
  return true;
}

}  // namespace

Scene landing_scene(double cx, double cy, double sx, double sy, double h) {
  Scene s;
  s.textures.push_back(load_texture("graf1.png"));      // floor
  s.textures.push_back(load_texture("box_in_scene.png"));  // platform top
  s.textures.push_back(load_texture("building.jpg"));   // platform sides
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  s.quads.push_back(make_quad(Eigen::Vector3d(cx - 6, cy - 6, 0), X, Y, 12, 12, 0, 0.0025));
  const Eigen::Vector3d c0(cx - sx / 2, cy - sy / 2, 0);
  s.quads.push_back(make_quad(c0 + h * Z, X, Y, sx, sy, 1, 0.0009));
  s.quads.push_back(make_quad(c0, X, Z, sx, h, 2, 0.0012));
  s.quads.push_back(make_quad(c0 + sy * Y, X, Z, sx, h, 2, 0.0012));
  s.quads.push_back(make_quad(c0, Y, Z, sy, h, 2, 0.0012));
  s.quads.push_back(make_quad(c0 + sx * X, Y, Z, sy, h, 2, 0.0012));
  s.platform_centre_w = Eigen::Vector3d(cx, cy, h);
  s.platform_height_m = h;
  s.platform_sx_m = sx;
  s.platform_sy_m = sy;
  return s;
}

Scene ingress_scene(double wall_x, double y0, double y1, double z0, double z1, bool with_opening) {
  Scene s;
  s.textures.push_back(load_texture("graf1.png"));     // wall
  s.textures.push_back(load_texture("aero1.jpg") * 0.45);  // what lies behind: a darker room
  s.textures.push_back(load_texture("building.jpg"));  // floor
  const Eigen::Vector3d Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ(), X = Eigen::Vector3d::UnitX();
  Quad wall = make_quad(Eigen::Vector3d(wall_x, -4, 0), Y, Z, 8, 4, 0, 0.0025);
  if (with_opening) {
    wall.has_hole = true;
    wall.hu0 = y0 + 4; wall.hu1 = y1 + 4; wall.hv0 = z0; wall.hv1 = z1;
  }
  s.quads.push_back(wall);
  s.quads.push_back(make_quad(Eigen::Vector3d(wall_x + 1.5, -6, 0), Y, Z, 12, 5, 1, 0.0025));
  s.quads.push_back(make_quad(Eigen::Vector3d(wall_x - 6, -6, 0), X, Y, 12, 12, 2, 0.004));
  s.wall_x_m = wall_x;
  s.opening_y0_m = y0; s.opening_y1_m = y1; s.opening_z0_m = z0; s.opening_z1_m = z1;
  return s;
}

cv::Mat render(const Scene& s, const CameraModel& cam, const VehiclePose& pose, const RenderOptions& opt) {
  cv::Mat acc(cam.height, cam.width, CV_32F, cv::Scalar(0));
  const Eigen::Matrix3d Rwc = pose.q_wb.toRotationMatrix() * mount_rotation(cam);
  const Eigen::Vector3d C = camera_centre_w(pose, cam);
  const int ss = std::max(1, opt.supersample);
  for (int y = 0; y < cam.height; ++y) {
    float* row = acc.ptr<float>(y);
    for (int x = 0; x < cam.width; ++x) {
      float sum = 0;
      for (int j = 0; j < ss; ++j) {
        for (int i = 0; i < ss; ++i) {
          // Pixel centres at integer coordinates (conventions.md); subsamples inside the pixel.
          const double u = x - 0.5 + (i + 0.5) / ss, v = y - 0.5 + (j + 0.5) / ss;
          const Point2 nrm = undistort_normalise(cam, u, v);
          const Eigen::Vector3d dir = Rwc * Eigen::Vector3d(nrm.x, nrm.y, 1.0);
          float val = 0;
          trace(s, C, dir, val);
          sum += val;
        }
      }
      row[x] = sum / static_cast<float>(ss * ss);
    }
  }
  cv::Mat noise(acc.size(), CV_32F);
  cv::RNG rng(opt.seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, opt.noise_sigma);
  acc = acc * opt.gain + noise;
  cv::Mat out;
  acc.convertTo(out, CV_8U);
  return out;
}

void set_down_mount(CameraModel& cam, double lx, double ly, double lz) {
  // z_c = -z_b, x_c = -y_b, y_c = -x_b: columns of R_c are the camera axes in body frame.
  const double R[9] = {0, -1, 0, -1, 0, 0, 0, 0, -1};
  for (int i = 0; i < 9; ++i) cam.r_cb[i] = R[i];
  cam.t_cb_m[0] = lx; cam.t_cb_m[1] = ly; cam.t_cb_m[2] = lz;
}

void set_forward_mount(CameraModel& cam, double lx, double ly, double lz) {
  // z_c = x_b, x_c = -y_b, y_c = -z_b.
  const double R[9] = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  for (int i = 0; i < 9; ++i) cam.r_cb[i] = R[i];
  cam.t_cb_m[0] = lx; cam.t_cb_m[1] = ly; cam.t_cb_m[2] = lz;
}

}  // namespace vision::synth
