#pragma once
// The effects of effects.hpp that act on the read-back image: blur, noise.

#include <opencv2/core.hpp>

#include "visform/core/rng.hpp"
#include "visform/render/effects.hpp"

namespace visform::render {

// Blur then additive Gaussian noise, in place; draws from `rng` only when the
// noise is on (one seed per frame, so the sequence is reproducible).
void applySensorEffects(cv::Mat& img, const Effects& fx, core::Rng& rng);

}  // namespace visform::render
