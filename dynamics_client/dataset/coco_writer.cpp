#include "dynamics_client/dataset/coco_writer.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

namespace bathyray {
namespace {

using OrderedJson = nlohmann::ordered_json;

constexpr std::string_view kImageKeys[] = {"id", "file_name", "width", "height"};
constexpr std::string_view kAnnotationKeys[] = {"id",   "image_id",     "category_id", "bbox",
                                                "area", "segmentation", "iscrowd"};

template <size_t N>
void AppendExtra(OrderedJson& target, const nlohmann::json& extra,
                 const std::string_view (&reserved)[N], const std::string& field) {
  if (extra.is_null()) return;
  if (!extra.is_object()) {
    throw std::invalid_argument(field + ": must be a JSON object, got " + extra.dump());
  }
  for (const auto& [key, value] : extra.items()) {
    for (std::string_view r : reserved) {
      if (key == r) throw std::invalid_argument(field + "." + key + ": reserved COCO field");
    }
    target[key] = value;
  }
}

// Fails now, naming the field, rather than at Write (nlohmann rejects invalid UTF-8).
void CheckSerialisable(const OrderedJson& json, const std::string& field) {
  try {
    (void)json.dump();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(field + ": " + e.what());
  }
}

OrderedJson CategoryJson(const CocoCategory& c) {
  OrderedJson json;
  json["id"] = c.id;
  json["name"] = c.name;
  json["supercategory"] = c.supercategory;
  return json;
}

// The one layout of every file written here: top-level keys in a fixed order, one array
// element per line.
class CocoFileWriter {
 public:
  explicit CocoFileWriter(const std::string& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "wb");
    if (file_ == nullptr) throw std::runtime_error(path + ": cannot open for writing");
    Raw("{");
  }
  ~CocoFileWriter() {
    if (file_ != nullptr) std::fclose(file_);
  }
  CocoFileWriter(const CocoFileWriter&) = delete;
  CocoFileWriter& operator=(const CocoFileWriter&) = delete;

  void Value(std::string_view key, const OrderedJson& value) {
    Key(key);
    Raw(value.dump());
  }
  void BeginArray(std::string_view key) {
    Key(key);
    Raw("[");
    elements_ = 0;
  }
  void Element(const OrderedJson& value) {
    Raw(elements_ == 0 ? "\n" : ",\n");
    Raw(value.dump());
    ++elements_;
  }
  void EndArray() { Raw(elements_ == 0 ? "]" : "\n]"); }
  void Close() {
    Raw("\n}\n");
    const bool failed = std::ferror(file_) != 0;
    const int closed = std::fclose(file_);
    file_ = nullptr;
    if (failed || closed != 0) throw std::runtime_error(path_ + ": write failed");
  }

 private:
  void Key(std::string_view key) {
    Raw(keys_ == 0 ? "\n\"" : ",\n\"");
    Raw(key);
    Raw("\": ");
    ++keys_;
  }
  void Raw(std::string_view text) { std::fwrite(text.data(), 1, text.size(), file_); }

  std::string path_;
  std::FILE* file_ = nullptr;
  int keys_ = 0;
  uint64_t elements_ = 0;
};

void WriteHead(CocoFileWriter& out, const nlohmann::json& info) {
  if (!info.is_object())
    throw std::invalid_argument("info: must be a JSON object, got " + info.dump());
  out.Value("info", OrderedJson(info));
  out.Value("licenses", OrderedJson::array());
}

void WriteCategories(CocoFileWriter& out, std::span<const CocoCategory> categories) {
  out.BeginArray("categories");
  for (const CocoCategory& c : categories) out.Element(CategoryJson(c));
  out.EndArray();
}

std::unordered_set<uint32_t> CategoryIds(std::span<const CocoCategory> categories) {
  std::unordered_set<uint32_t> ids;
  for (const CocoCategory& c : categories) {
    if (!ids.insert(c.id).second) {
      throw std::invalid_argument("categories: duplicate id " + std::to_string(c.id));
    }
  }
  return ids;
}

OrderedJson ReadFragment(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open COCO fragment");
  OrderedJson json;
  try {
    json = OrderedJson::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  if (!json.is_object() || json.size() != 2 || !json.contains("images") ||
      !json.contains("annotations") || !json["images"].is_array() ||
      !json["annotations"].is_array()) {
    throw std::runtime_error(path +
                             ": a COCO fragment is {\"images\": [...], \"annotations\": [...]}");
  }
  return json;
}

uint64_t UnsignedField(const OrderedJson& object, const char* key, const std::string& where) {
  if (!object.is_object() || !object.contains(key) || !object[key].is_number_unsigned()) {
    throw std::runtime_error(where + "." + key + ": missing or not an unsigned integer");
  }
  return object[key].get<uint64_t>();
}

// The "images" and "annotations" arrays, shared by whole files and fragments.
void WriteImagesAndAnnotations(CocoFileWriter& out, const std::vector<OrderedJson>& images,
                               const std::vector<OrderedJson>& annotations) {
  out.BeginArray("images");
  for (const OrderedJson& image : images) out.Element(image);
  out.EndArray();
  out.BeginArray("annotations");
  for (const OrderedJson& annotation : annotations) out.Element(annotation);
  out.EndArray();
}

}  // namespace

void CocoDataset::AddCategory(uint32_t id, std::string name, std::string supercategory) {
  for (const CocoCategory& c : categories_) {
    if (c.id == id) throw std::invalid_argument("category.id: duplicate " + std::to_string(id));
  }
  if (name.empty()) throw std::invalid_argument("category " + std::to_string(id) + ".name: empty");
  CocoCategory category{id, std::move(name), std::move(supercategory)};
  CheckSerialisable(CategoryJson(category), "category " + std::to_string(id));
  categories_.push_back(std::move(category));
}

void CocoDataset::SetInfo(nlohmann::json info) {
  if (!info.is_object())
    throw std::invalid_argument("info: must be a JSON object, got " + info.dump());
  info_ = std::move(info);
}

uint64_t CocoDataset::AddImage(const std::string& file_name, uint32_t width, uint32_t height,
                               const nlohmann::json& extra) {
  const uint64_t id = images_.size() + 1;
  const std::string field = "image " + std::to_string(id);
  if (file_name.empty()) throw std::invalid_argument(field + ".file_name: empty");
  if (width == 0 || height == 0) {
    throw std::invalid_argument(field + ": size " + std::to_string(width) + " x " +
                                std::to_string(height) + " has no pixels");
  }
  OrderedJson image;
  image["id"] = id;
  image["file_name"] = file_name;
  image["width"] = width;
  image["height"] = height;
  AppendExtra(image, extra, kImageKeys, field + ".extra");
  CheckSerialisable(image, field);
  images_.push_back(std::move(image));
  sizes_.push_back({width, height});
  return id;
}

uint64_t CocoDataset::AddAnnotation(uint64_t image_id, uint32_t category_id,
                                    const MaskInstance& instance,
                                    std::span<const uint32_t> rle_counts,
                                    const nlohmann::json& extra) {
  const uint64_t id = annotations_.size() + 1;
  const std::string field =
      "annotation " + std::to_string(id) + " (object " + std::to_string(instance.object_id) + ")";
  if (image_id == 0 || image_id > sizes_.size()) {
    throw std::invalid_argument(field + ".image_id: no image " + std::to_string(image_id));
  }
  const ImageSize size = sizes_[image_id - 1];
  if (instance.x_min > instance.x_max || instance.y_min > instance.y_max ||
      instance.x_max >= size.width || instance.y_max >= size.height) {
    throw std::invalid_argument(field + ".bbox: x " + std::to_string(instance.x_min) + ".." +
                                std::to_string(instance.x_max) + ", y " +
                                std::to_string(instance.y_min) + ".." +
                                std::to_string(instance.y_max) + " not inside image " +
                                std::to_string(size.width) + " x " + std::to_string(size.height));
  }
  const uint64_t box_pixels = uint64_t{instance.BoxWidth()} * instance.BoxHeight();
  if (instance.pixel_count == 0 || instance.pixel_count > box_pixels) {
    throw std::invalid_argument(field + ".area: " + std::to_string(instance.pixel_count) +
                                " not in 1.." + std::to_string(box_pixels));
  }
  uint64_t total = 0;
  uint64_t foreground = 0;
  for (size_t k = 0; k < rle_counts.size(); ++k) {
    total += rle_counts[k];
    if (k % 2 == 1) foreground += rle_counts[k];
  }
  if (total != uint64_t{size.width} * size.height || foreground != instance.pixel_count) {
    throw std::invalid_argument(field + ".segmentation.counts: sum " + std::to_string(total) +
                                " (foreground " + std::to_string(foreground) + "), expected " +
                                std::to_string(uint64_t{size.width} * size.height) + " (" +
                                std::to_string(instance.pixel_count) + ")");
  }
  OrderedJson annotation;
  annotation["id"] = id;
  annotation["image_id"] = image_id;
  annotation["category_id"] = category_id;
  annotation["bbox"] = {instance.x_min, instance.y_min, instance.BoxWidth(), instance.BoxHeight()};
  annotation["area"] = instance.pixel_count;
  OrderedJson segmentation;
  segmentation["size"] = {size.height, size.width};
  segmentation["counts"] = OrderedJson(std::vector<uint32_t>(rle_counts.begin(), rle_counts.end()));
  annotation["segmentation"] = std::move(segmentation);
  annotation["iscrowd"] = 0;
  AppendExtra(annotation, extra, kAnnotationKeys, field + ".extra");
  CheckSerialisable(annotation, field);
  annotations_.push_back(std::move(annotation));
  return id;
}

void CocoDataset::Write(const std::string& path) const {
  const std::unordered_set<uint32_t> known = CategoryIds(categories_);
  for (const OrderedJson& a : annotations_) {
    const uint32_t category = a["category_id"].get<uint32_t>();
    if (!known.contains(category)) {
      throw std::invalid_argument("annotation " + a["id"].dump() + ".category_id: " +
                                  std::to_string(category) + " is not a category");
    }
  }
  CocoFileWriter out(path);
  WriteHead(out, info_);
  WriteImagesAndAnnotations(out, images_, annotations_);
  WriteCategories(out, categories_);
  out.Close();
}

void CocoDataset::WriteFragment(const std::string& path) const {
  CocoFileWriter out(path);
  WriteImagesAndAnnotations(out, images_, annotations_);
  out.Close();
}

CocoCounts MergeCocoFragments(std::span<const std::string> fragment_paths,
                              std::span<const CocoCategory> categories, const nlohmann::json& info,
                              const std::string& out_path) {
  const std::unordered_set<uint32_t> known = CategoryIds(categories);
  CocoFileWriter out(out_path);
  WriteHead(out, info);

  // Images first (pass 1), then annotations (pass 2), so only one fragment is in memory.
  std::vector<std::unordered_map<uint64_t, uint64_t>> global_image_id(fragment_paths.size());
  CocoCounts counts;
  out.BeginArray("images");
  for (size_t f = 0; f < fragment_paths.size(); ++f) {
    const std::string& path = fragment_paths[f];
    OrderedJson fragment = ReadFragment(path);
    for (OrderedJson& image : fragment["images"]) {
      const uint64_t local = UnsignedField(image, "id", path + ": image");
      if (!global_image_id[f].emplace(local, counts.images + 1).second) {
        throw std::runtime_error(path + ": duplicate image id " + std::to_string(local));
      }
      image["id"] = ++counts.images;
      out.Element(image);
    }
  }
  out.EndArray();

  out.BeginArray("annotations");
  for (size_t f = 0; f < fragment_paths.size(); ++f) {
    const std::string& path = fragment_paths[f];
    OrderedJson fragment = ReadFragment(path);
    for (OrderedJson& annotation : fragment["annotations"]) {
      const std::string where = path + ": annotation";
      (void)UnsignedField(annotation, "id", where);
      const uint64_t local_image = UnsignedField(annotation, "image_id", where);
      const uint64_t category = UnsignedField(annotation, "category_id", where);
      const auto image = global_image_id[f].find(local_image);
      if (image == global_image_id[f].end()) {
        throw std::runtime_error(where + ".image_id: no image " + std::to_string(local_image) +
                                 " in this fragment");
      }
      if (category > UINT32_MAX || !known.contains(static_cast<uint32_t>(category))) {
        throw std::runtime_error(where + ".category_id: " + std::to_string(category) +
                                 " is not a category");
      }
      annotation["id"] = ++counts.annotations;
      annotation["image_id"] = image->second;
      out.Element(annotation);
    }
  }
  out.EndArray();
  WriteCategories(out, categories);
  out.Close();
  return counts;
}

}  // namespace bathyray
