#pragma once
// PNG files that carry their print resolution (a pHYs chunk), so a printer
// driver reproduces the markers at their physical size.

#include <opencv2/core.hpp>
#include <string>

namespace visform::tools {

// Writes `img` as PNG with a pHYs chunk of `dpi` dots per inch; throws
// core::Error naming the file when encoding or writing fails.
void writePngWithDpi(const std::string& path, const cv::Mat& img, double dpi);

}  // namespace visform::tools
