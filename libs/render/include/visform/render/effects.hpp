#pragma once
// Image degradations of the synthetic camera (Fig. 4.29 and beyond). All are
// off by default; the random ones draw from the core::Rng passed to render(),
// so the same seed gives the same image.
//
// Applied in this order: fog (per fragment, from its distance to the camera),
// lighting (gain, offset, gradient), then blur (optics), then noise (sensor).

#include <Eigen/Core>

namespace visform::render {

struct Effects {
  // Fog: I = f·I + (1 − f)·fog_grey with f = exp(−fog_density·distance);
  // distance is the fragment's Euclidean distance from the camera (the depth
  // the depth buffer resolves), so contrast falls with depth.
  double fog_density = 0.0;  // 1/m
  double fog_grey = 0.8;     // [0, 1]
  // Lighting: I = gain·I + offset + gradient·(pixel − image centre), in grey
  // levels of 0..255 (offset) and grey levels per pixel (gradient).
  double gain = 1.0;
  double offset = 0.0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
  // Gaussian blur, sigma in pixels (0 = off).
  double blur_sigma = 0.0;
  // Additive Gaussian noise, standard deviation in grey levels (0 = off).
  double noise_stddev = 0.0;
};

}  // namespace visform::render
