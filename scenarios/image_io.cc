#include "scenarios/image_io.h"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "robot/util/atomic_file.h"

namespace vtrb::scenarios {
namespace {

cv::Mat AsMat(const robot::RgbImage& image) {
  return cv::Mat(image.height, image.width, CV_8UC3,
                 const_cast<std::uint8_t*>(image.pixels.data()));
}

}  // namespace

void WritePng(const std::filesystem::path& path, const robot::RgbImage& image) {
  cv::Mat bgr;
  cv::cvtColor(AsMat(image), bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", bgr, png))
    throw std::runtime_error(path.string() + ": PNG encoding failed");
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

robot::RgbImage MakeContactSheet(const std::vector<ContactTile>& tiles, int columns,
                                 int tile_width) {
  if (tiles.empty()) return {};
  const robot::RgbImage& first = *tiles.front().image;
  const int tile_height = tile_width * first.height / first.width;
  const int gap = 4;
  const int cols = std::min<int>(columns, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  robot::RgbImage sheet(cols * tile_width + (cols + 1) * gap,
                        rows * tile_height + (rows + 1) * gap);
  std::fill(sheet.pixels.begin(), sheet.pixels.end(), 255);
  cv::Mat canvas = AsMat(sheet);

  // Scale each tile into its cell and draw its label in the bottom-right corner.
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const int col = static_cast<int>(i) % cols;
    const int row = static_cast<int>(i) / cols;
    const cv::Rect cell(gap + col * (tile_width + gap), gap + row * (tile_height + gap), tile_width,
                        tile_height);
    cv::Mat target = canvas(cell);
    cv::resize(AsMat(*tiles[i].image), target, target.size(), 0, 0, cv::INTER_AREA);
    const double scale = tile_width / 300.0;
    int baseline = 0;
    const cv::Size text =
        cv::getTextSize(tiles[i].label, cv::FONT_HERSHEY_DUPLEX, scale, 1, &baseline);
    const cv::Point origin(cell.width - text.width - 8, cell.height - 8);
    cv::rectangle(target,
                  cv::Rect(origin.x - 4, origin.y - text.height - 4, text.width + 8,
                           text.height + baseline + 6),
                  cv::Scalar(30, 30, 30), cv::FILLED);
    cv::putText(target, tiles[i].label, origin, cv::FONT_HERSHEY_DUPLEX, scale,
                cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
  }
  return sheet;
}

}  // namespace vtrb::scenarios
