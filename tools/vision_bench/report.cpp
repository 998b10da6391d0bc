#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "visform/core/error.hpp"

namespace visform::bench {

int distanceBin(double range) {
  return std::clamp(static_cast<int>(range / kBinWidth), 0, kBins - 1);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

namespace {

double rate(long detected, long present) {
  return present > 0 ? static_cast<double>(detected) / present : std::nan("");
}

double visformMedian(const std::vector<MethodStats>& methods) {
  for (const auto& m : methods) {
    if (m.name == "visform") return percentile(m.ms3, 0.5);
  }
  return std::nan("");
}

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

double maxRange(const MethodStats& m) {
  double reach = 0.0;
  for (int b = 0; b < kBins; ++b) {
    if (m.present[0][b] > 0 && rate(m.detected[0][b], m.present[0][b]) >= 0.95)
      reach = (b + 1) * kBinWidth;
  }
  return reach;
}

nlohmann::json toJson(const std::vector<MethodStats>& methods, int frames) {
  nlohmann::json j;
  j["frames"] = frames;
  const double base = visformMedian(methods);
  for (const auto& m : methods) {
    nlohmann::json o;
    o["median_ms"] = num(percentile(m.ms3, 0.5));
    o["p99_ms"] = num(percentile(m.ms3, 0.99));
    o["median_ms_all_frames"] = num(percentile(m.ms_all, 0.5));
    o["median_ratio_to_visform"] = num(percentile(m.ms3, 0.5) / base);
    o["wrong_ids"] = m.wrong_ids;
    o["detections"] = m.detections;
    o["max_range_m"] = maxRange(m);
    for (int c = 0; c < kConditionCount; ++c) {
      const ErrorSet& e = m.spec_errors[c];
      o[conditionName(static_cast<Condition>(c))] = {
          {"detection_rate", num(rate(m.spec_detected[c], m.spec_present[c]))},
          {"robots", m.spec_present[c]},
          {"range_err_pct_median", num(percentile(e.ell_pct, 0.5))},
          {"range_err_pct_p95", num(percentile(e.ell_pct, 0.95))},
          {"bearing_err_deg_median", num(percentile(e.alpha_deg, 0.5))},
          {"heading_err_deg_median", num(percentile(e.theta_deg, 0.5))}};
    }
    j["methods"][m.name] = o;
  }
  return j;
}

void printTables(const std::vector<MethodStats>& methods, int frames) {
  const double base = visformMedian(methods);
  std::printf("\nvisform-vision-bench: %d frames (640x480, one thread; ms = thread CPU time)\n\n",
              frames);
  std::printf("%-14s %9s %9s %9s %8s %8s %9s\n", "method", "med ms(3)", "p99 ms(3)", "med ms",
              "x visf", "wrongID", "reach m");
  for (const auto& m : methods) {
    std::printf("%-14s %9.3f %9.3f %9.3f %8.2f %8ld %9.1f\n", m.name.c_str(),
                percentile(m.ms3, 0.5), percentile(m.ms3, 0.99), percentile(m.ms_all, 0.5),
                percentile(m.ms3, 0.5) / base, m.wrong_ids, maxRange(m));
  }
  std::printf("\nIn spec (one robot fully in view, 0.3-3 m, |heading| <= 80 deg):\n");
  std::printf("%-14s %-9s %7s %6s %9s %9s %9s %9s\n", "method", "condition", "robots", "det %",
              "ell% med", "ell% p95", "alpha med", "theta med");
  for (const auto& m : methods) {
    for (int c = 0; c < kConditionCount; ++c) {
      const ErrorSet& e = m.spec_errors[c];
      std::printf("%-14s %-9s %7ld %6.2f %9.3f %9.3f %9.3f %9.3f\n", m.name.c_str(),
                  conditionName(static_cast<Condition>(c)), m.spec_present[c],
                  100.0 * rate(m.spec_detected[c], m.spec_present[c]), percentile(e.ell_pct, 0.5),
                  percentile(e.ell_pct, 0.95), percentile(e.alpha_deg, 0.5),
                  percentile(e.theta_deg, 0.5));
    }
  }
  std::printf(
      "\nDetection rate %% per distance bin (clean, one robot, |heading| <= 90 deg):\n%-14s",
      "method");
  for (int b = 0; b < kBins; ++b) std::printf(" %4.1f-%-4.1f", b * kBinWidth, (b + 1) * kBinWidth);
  std::printf("\n");
  for (const auto& m : methods) {
    std::printf("%-14s", m.name.c_str());
    for (int b = 0; b < kBins; ++b)
      std::printf(" %9.1f", 100.0 * rate(m.detected[0][b], m.present[0][b]));
    std::printf("\n");
  }
  std::printf("\nMedian |ell error| %% per distance bin (clean):\n");
  for (const auto& m : methods) {
    std::printf("%-14s", m.name.c_str());
    for (int b = 0; b < kBins; ++b) std::printf(" %9.3f", percentile(m.bin_errors[b].ell_pct, 0.5));
    std::printf("\n");
  }
}

void writeCsv(const std::vector<MethodStats>& methods, const std::filesystem::path& dir) {
  auto open = [&dir](const char* name) {
    std::ofstream f(dir / name);
    if (!f) throw core::Error((dir / name).string() + ": cannot write");
    return f;
  };
  auto det = open("detection.csv");
  det << "method,condition,bin_lo_m,bin_hi_m,present,detected,rate\n";
  auto pose = open("pose.csv");
  pose << "method,bin_lo_m,bin_hi_m,n,ell_err_pct_median,ell_err_pct_p95,alpha_err_deg_median,"
          "theta_err_deg_median\n";
  auto timing = open("timing.csv");
  timing << "method,median_ms_3robots,p99_ms_3robots,median_ms_all,ratio_to_visform,wrong_ids,max_"
            "range_m\n";
  const double base = visformMedian(methods);
  for (const auto& m : methods) {
    for (int c = 0; c < kConditionCount; ++c) {
      for (int b = 0; b < kBins; ++b) {
        det << m.name << "," << conditionName(static_cast<Condition>(c)) << "," << b * kBinWidth
            << "," << (b + 1) * kBinWidth << "," << m.present[c][b] << "," << m.detected[c][b]
            << "," << rate(m.detected[c][b], m.present[c][b]) << "\n";
      }
    }
    for (int b = 0; b < kBins; ++b) {
      const ErrorSet& e = m.bin_errors[b];
      pose << m.name << "," << b * kBinWidth << "," << (b + 1) * kBinWidth << "," << e.ell_pct.size()
           << "," << percentile(e.ell_pct, 0.5) << "," << percentile(e.ell_pct, 0.95) << ","
           << percentile(e.alpha_deg, 0.5) << "," << percentile(e.theta_deg, 0.5) << "\n";
    }
    timing << m.name << "," << percentile(m.ms3, 0.5) << "," << percentile(m.ms3, 0.99) << ","
           << percentile(m.ms_all, 0.5) << "," << percentile(m.ms3, 0.5) / base << "," << m.wrong_ids
           << "," << maxRange(m) << "\n";
  }
}

namespace {

const std::array<cv::Scalar, 8> kColours = {cv::Scalar(200, 80, 0),  cv::Scalar(0, 140, 255),
                                            cv::Scalar(0, 160, 0),   cv::Scalar(0, 0, 220),
                                            cv::Scalar(160, 0, 160), cv::Scalar(120, 120, 0),
                                            cv::Scalar(60, 60, 60),  cv::Scalar(0, 200, 200)};

// A line chart of series[method][bin] over the distance bins.
void lineChart(const std::vector<MethodStats>& methods,
               const std::vector<std::vector<double>>& series, const std::string& title,
               const std::string& yLabel, double yMax, const std::filesystem::path& file) {
  const int W = 820, H = 480, L = 70, R = 170, T = 40, B = 50;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const int pw = W - L - R, ph = H - T - B;
  auto X = [&](double x) { return L + static_cast<int>(pw * x / (kBins * kBinWidth)); };
  auto Y = [&](double y) { return T + ph - static_cast<int>(ph * std::clamp(y / yMax, 0.0, 1.0)); };
  cv::rectangle(img, cv::Point(L, T), cv::Point(L + pw, T + ph), cv::Scalar(0, 0, 0));
  for (int i = 0; i <= 5; ++i) {
    const double y = yMax * i / 5;
    cv::line(img, cv::Point(L, Y(y)), cv::Point(L + pw, Y(y)), cv::Scalar(225, 225, 225));
    char t[32];
    std::snprintf(t, sizeof t, "%.3g", y);
    cv::putText(img, t, cv::Point(8, Y(y) + 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
  }
  for (int b = 0; b <= kBins; ++b) {
    char t[16];
    std::snprintf(t, sizeof t, "%.1f", b * kBinWidth);
    cv::putText(img, t, cv::Point(X(b * kBinWidth) - 8, T + ph + 18), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
  }
  cv::putText(img, title, cv::Point(L, 25), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::putText(img, "distance to marker plane (m)", cv::Point(L + pw / 2 - 100, H - 10),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, yLabel, cv::Point(L + 5, T + 15), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(0, 0, 0));
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const cv::Scalar c = kColours[m % kColours.size()];
    cv::Point prev(-1, -1);
    for (int b = 0; b < kBins; ++b) {
      const double v = series[m][b];
      if (!std::isfinite(v)) {
        prev = cv::Point(-1, -1);
        continue;
      }
      const cv::Point p(X((b + 0.5) * kBinWidth), Y(v));
      cv::circle(img, p, 3, c, cv::FILLED, cv::LINE_AA);
      if (prev.x >= 0) cv::line(img, prev, p, c, 2, cv::LINE_AA);
      prev = p;
    }
    const int ly = T + 20 + 20 * static_cast<int>(m);
    cv::line(img, cv::Point(L + pw + 10, ly), cv::Point(L + pw + 30, ly), c, 2);
    cv::putText(img, methods[m].name, cv::Point(L + pw + 35, ly + 4), cv::FONT_HERSHEY_SIMPLEX,
                0.45, c, 1, cv::LINE_AA);
  }
  cv::imwrite(file.string(), img);
}

void timingChart(const std::vector<MethodStats>& methods, const std::filesystem::path& file) {
  const int W = 820, H = 420, L = 140, T = 40, R = 40;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double maxV = 0.0;
  for (const auto& m : methods) maxV = std::max(maxV, percentile(m.ms3, 0.99));
  if (!(maxV > 0)) maxV = 1.0;
  const int pw = W - L - R;
  cv::putText(img, "ms per 640x480 frame, 3 robots in view, one thread (bar: median, tick: p99)",
              cv::Point(10, 25), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const int y = T + 20 + 50 * static_cast<int>(m);
    const double med = percentile(methods[m].ms3, 0.5), p99 = percentile(methods[m].ms3, 0.99);
    const cv::Scalar c = kColours[m % kColours.size()];
    cv::rectangle(img, cv::Point(L, y), cv::Point(L + static_cast<int>(pw * med / maxV), y + 28), c,
                  cv::FILLED);
    const int px = L + static_cast<int>(pw * p99 / maxV);
    cv::line(img, cv::Point(px, y - 4), cv::Point(px, y + 32), cv::Scalar(0, 0, 0), 2);
    cv::putText(img, methods[m].name, cv::Point(10, y + 19), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0));
    char t[48];
    std::snprintf(t, sizeof t, "%.2f / %.2f", med, p99);
    cv::putText(img, t, cv::Point(L + 5, y + 19), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(255, 255, 255));
  }
  cv::imwrite(file.string(), img);
}

}  // namespace

void writePlots(const std::vector<MethodStats>& methods, const std::filesystem::path& dir) {
  std::vector<std::vector<double>> det, ell;
  for (const auto& m : methods) {
    std::vector<double> d(kBins), e(kBins);
    for (int b = 0; b < kBins; ++b) {
      d[b] = 100.0 * rate(m.detected[0][b], m.present[0][b]);
      e[b] = percentile(m.bin_errors[b].ell_pct, 0.5);
    }
    det.push_back(d);
    ell.push_back(e);
  }
  lineChart(methods, det, "Detection rate, clean, one robot (|heading| <= 90 deg)", "%", 100.0,
            dir / "detection_rate.png");
  double ellMax = 0.0;
  for (const auto& s : ell) {
    for (double v : s) {
      if (std::isfinite(v)) ellMax = std::max(ellMax, v);
    }
  }
  lineChart(methods, ell, "Median |ell error|, clean", "%", ellMax > 0 ? 1.1 * ellMax : 1.0,
            dir / "range_error.png");
  timingChart(methods, dir / "timing.png");
}

}  // namespace visform::bench
