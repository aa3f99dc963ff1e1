#include "dynamics_client/dataset/yolo_writer.h"

#include <charconv>
#include <fstream>
#include <stdexcept>

namespace bathyray {
namespace {

// Locale-independent fixed notation, correctly rounded from the double.
void AppendFixed6(std::string& out, double value) {
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, 6);
  out.append(buffer, result.ptr);
}

// YAML double-quoted scalar.
std::string Quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      throw std::invalid_argument("yolo dataset yaml: control character in \"" + std::string(text) +
                                  "\"");
    } else {
      out += c;
    }
  }
  return out + "\"";
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace

std::string YoloLabelLine(uint32_t class_index, const MaskInstance& instance, uint32_t width,
                          uint32_t height) {
  if (width == 0 || height == 0 || instance.x_min > instance.x_max ||
      instance.y_min > instance.y_max || instance.x_max >= width || instance.y_max >= height) {
    throw std::invalid_argument(
        "yolo label of object " + std::to_string(instance.object_id) + ": box x " +
        std::to_string(instance.x_min) + ".." + std::to_string(instance.x_max) + ", y " +
        std::to_string(instance.y_min) + ".." + std::to_string(instance.y_max) +
        " not inside image " + std::to_string(width) + " x " + std::to_string(height));
  }
  const double w = static_cast<double>(width);
  const double h = static_cast<double>(height);
  std::string line = std::to_string(class_index);
  line += ' ';
  AppendFixed6(line, (static_cast<double>(instance.x_min) + 0.5 * instance.BoxWidth()) / w);
  line += ' ';
  AppendFixed6(line, (static_cast<double>(instance.y_min) + 0.5 * instance.BoxHeight()) / h);
  line += ' ';
  AppendFixed6(line, static_cast<double>(instance.BoxWidth()) / w);
  line += ' ';
  AppendFixed6(line, static_cast<double>(instance.BoxHeight()) / h);
  return line;
}

void WriteYoloLabels(const std::string& path, std::span<const MaskInstance> instances,
                     const std::function<uint32_t(uint32_t object_id)>& class_index_of,
                     uint32_t width, uint32_t height) {
  std::string text;
  for (const MaskInstance& instance : instances) {
    text += YoloLabelLine(class_index_of(instance.object_id), instance, width, height);
    text += '\n';
  }
  WriteText(path, text);
}

void WriteYoloDatasetYaml(const std::string& path, std::span<const std::string> class_names,
                          std::string_view train_images, std::string_view val_images,
                          std::string_view dataset_root) {
  if (class_names.empty()) throw std::invalid_argument("yolo dataset yaml: no class names");
  std::string text = "# Ultralytics YOLO dataset written by bathyray.\n";
  if (!dataset_root.empty()) text += "path: " + Quoted(dataset_root) + "\n";
  text += "train: " + Quoted(train_images) + "\n";
  text += "val: " + Quoted(val_images) + "\n";
  text += "nc: " + std::to_string(class_names.size()) + "\n";
  text += "names:\n";
  for (size_t k = 0; k < class_names.size(); ++k) {
    if (class_names[k].empty()) {
      throw std::invalid_argument("yolo dataset yaml: names[" + std::to_string(k) + "] is empty");
    }
    text += "  " + std::to_string(k) + ": " + Quoted(class_names[k]) + "\n";
  }
  WriteText(path, text);
}

}  // namespace bathyray
