#include "sensor_effects.hpp"

#include <opencv2/imgproc.hpp>

namespace visform::render {

void applySensorEffects(cv::Mat& img, const Effects& fx, core::Rng& rng) {
  if (fx.blur_sigma > 0.0) {
    cv::GaussianBlur(img, img, cv::Size(0, 0), fx.blur_sigma, fx.blur_sigma, cv::BORDER_REPLICATE);
  }
  if (fx.noise_stddev > 0.0) {
    cv::RNG cvRng(rng.engine()());
    cv::Mat noise(img.size(), CV_32FC(img.channels()));
    cvRng.fill(noise, cv::RNG::NORMAL, 0.0, fx.noise_stddev);
    cv::Mat f;
    img.convertTo(f, CV_32F);
    f += noise;
    f.convertTo(img, img.type());  // rounds and saturates to 0..255
  }
}

}  // namespace visform::render
