#include "node/reference/image_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/check.hpp"

namespace cl {

namespace {

// The channel as a plane of floats.
std::vector<float> plane(ChannelRef r) {
  const int c = r.image.channelIndex(r.channel);
  if (c < 0) throw InternalError("no channel '" + std::string(r.channel) + "'");
  std::vector<float> out(static_cast<std::size_t>(r.image.width()) * r.image.height());
  for (int y = 0; y < r.image.height(); ++y)
    for (int x = 0; x < r.image.width(); ++x)
      out[static_cast<std::size_t>(y) * r.image.width() + x] = r.image.at(x, y, c);
  return out;
}

// Separable Gaussian blur (σ = 1.5, radius 5) with clamped borders.
std::vector<double> gaussian(const std::vector<double>& v, int w, int h) {
  double k[11], sum = 0.0;
  for (int i = -5; i <= 5; ++i) sum += k[i + 5] = std::exp(-i * i / (2.0 * 1.5 * 1.5));
  for (double& x : k) x /= sum;
  std::vector<double> tmp(v.size()), out(v.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int i = -5; i <= 5; ++i) s += k[i + 5] * v[y * w + std::clamp(x + i, 0, w - 1)];
      tmp[y * w + x] = s;
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int i = -5; i <= 5; ++i) s += k[i + 5] * tmp[std::clamp(y + i, 0, h - 1) * w + x];
      out[y * w + x] = s;
    }
  return out;
}

}  // namespace

std::vector<bool> surfaceMask(const compositor::Image& depthImage) {
  const int z = depthImage.channelIndex("Z");
  CL_CHECK_GE(z, 0);
  std::vector<bool> mask(static_cast<std::size_t>(depthImage.width()) * depthImage.height());
  for (int y = 0; y < depthImage.height(); ++y)
    for (int x = 0; x < depthImage.width(); ++x)
      mask[static_cast<std::size_t>(y) * depthImage.width() + x] =
          std::isfinite(depthImage.at(x, y, z));
  return mask;
}

double rmse(ChannelRef a, ChannelRef b, const std::vector<bool>& mask) {
  CL_CHECK_EQ(a.image.width(), b.image.width());
  CL_CHECK_EQ(a.image.height(), b.image.height());
  const std::vector<float> pa = plane(a), pb = plane(b);
  CL_CHECK_EQ(mask.size(), pa.size());
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < pa.size(); ++i)
    if (mask[i]) sum += (pa[i] - pb[i]) * static_cast<double>(pa[i] - pb[i]), ++n;
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

double rmse(const compositor::Image& a, const compositor::Image& b,
            std::initializer_list<const char*> channels) {
  const std::vector<bool> all(static_cast<std::size_t>(a.width()) * a.height(), true);
  double sum = 0.0;
  for (const char* c : channels) {
    const double e = rmse({a, c}, {b, c}, all);
    sum += e * e;
  }
  return std::sqrt(sum / static_cast<double>(channels.size()));
}

double ssim(ChannelRef a, ChannelRef b, const std::vector<bool>& mask) {
  CL_CHECK_EQ(a.image.width(), b.image.width());
  CL_CHECK_EQ(a.image.height(), b.image.height());
  const int w = a.image.width(), h = a.image.height();
  const std::vector<float> pa = plane(a), pb = plane(b);
  std::vector<double> x(pa.begin(), pa.end()), y(pb.begin(), pb.end()), xx(x.size()), yy(x.size()),
      xy(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    xx[i] = x[i] * x[i], yy[i] = y[i] * y[i], xy[i] = x[i] * y[i];
  const auto mx = gaussian(x, w, h), my = gaussian(y, w, h), mxx = gaussian(xx, w, h),
             myy = gaussian(yy, w, h), mxy = gaussian(xy, w, h);
  constexpr double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!mask[i]) continue;
    const double vx = mxx[i] - mx[i] * mx[i], vy = myy[i] - my[i] * my[i],
                 cxy = mxy[i] - mx[i] * my[i];
    sum += ((2 * mx[i] * my[i] + c1) * (2 * cxy + c2)) /
           ((mx[i] * mx[i] + my[i] * my[i] + c1) * (vx + vy + c2));
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : 1.0;
}

}  // namespace cl
