#include "core/motion/bvh.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "core/geometry/internal/number_parse.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {
namespace {

constexpr double kDegrees = M_PI / 180.0;
// Real skeletons nest a few dozen joints deep; the parser recurses once per level, so a
// bound keeps a hostile file from overflowing the stack.
constexpr int kMaxJointDepth = 256;
// Seconds. Resampling makes duration * fps frames, so an absurd frame time would ask for
// an absurd allocation; real files use 1/24 s to 1/480 s.
constexpr double kMaxFrameTime = 10.0;

struct Token {
  absl::string_view text;
  int line;
};

// Splits the hierarchy into whitespace-separated tokens, keeping line numbers, and
// remembers each line's full text (joint names run to the end of their line).
class Tokenizer {
 public:
  Tokenizer(std::vector<absl::string_view> lines, absl::string_view source)
      : lines_(std::move(lines)), source_(source) {}

  bool Done() const { return line_ >= static_cast<int>(lines_.size()); }

  // The next token, or an error at end of input.
  absl::StatusOr<Token> Next(absl::string_view expecting) {
    while (!Done()) {
      if (tokens_.empty()) {
        tokens_ = absl::StrSplit(lines_[line_], absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
        token_ = 0;
      }
      if (token_ < tokens_.size()) return Token{tokens_[token_++], line_ + 1};
      tokens_.clear();
      ++line_;
    }
    return absl::InvalidArgumentError(
        absl::StrCat(source_, ": unexpected end of file (expected ", expecting, ")"));
  }

  // The rest of the current line (a joint name may contain spaces).
  absl::StatusOr<Token> RestOfLine(absl::string_view expecting) {
    if (tokens_.empty() || token_ >= tokens_.size()) {
      return Error(line_ + 1, absl::StrCat("expected ", expecting));
    }
    const char* begin = tokens_[token_].data();
    const absl::string_view line = lines_[line_];
    absl::string_view rest(begin, static_cast<size_t>(line.data() + line.size() - begin));
    token_ = tokens_.size();
    return Token{absl::StripAsciiWhitespace(rest), line_ + 1};
  }

  // Moves to the start of the next line; returns its index.
  int NextLine() {
    if (!tokens_.empty()) {
      tokens_.clear();
      ++line_;
    }
    return line_;
  }

  absl::Status Error(int line, absl::string_view problem) const {
    return absl::InvalidArgumentError(absl::StrCat(source_, ":", line, ": ", problem));
  }

  absl::StatusOr<double> Number(absl::string_view what) {
    SMD_ASSIGN_OR_RETURN(Token t, Next(what));
    double value;
    if (!internal::ParseDouble(t.text, &value)) {
      return Error(t.line, absl::StrCat("malformed ", what, " '", t.text, "'"));
    }
    if (!std::isfinite(value)) return Error(t.line, absl::StrCat(what, " is not finite"));
    return value;
  }

  absl::Status Expect(absl::string_view keyword) {
    SMD_ASSIGN_OR_RETURN(Token t, Next(keyword));
    if (t.text != keyword) {
      return Error(t.line, absl::StrCat("expected '", keyword, "', found '", t.text, "'"));
    }
    return absl::OkStatus();
  }

  const std::vector<absl::string_view>& lines() const { return lines_; }

 private:
  std::vector<absl::string_view> lines_;
  absl::string_view source_;
  int line_ = 0;
  std::vector<absl::string_view> tokens_;
  size_t token_ = 0;
};

absl::StatusOr<BvhChannel> ChannelFromName(absl::string_view name) {
  if (name == "Xposition") return BvhChannel::kXposition;
  if (name == "Yposition") return BvhChannel::kYposition;
  if (name == "Zposition") return BvhChannel::kZposition;
  if (name == "Xrotation") return BvhChannel::kXrotation;
  if (name == "Yrotation") return BvhChannel::kYrotation;
  if (name == "Zrotation") return BvhChannel::kZrotation;
  return absl::InvalidArgumentError("unknown channel");
}

bool IsRotation(BvhChannel c) {
  return c == BvhChannel::kXrotation || c == BvhChannel::kYrotation || c == BvhChannel::kZrotation;
}

Eigen::Vector3d Axis(BvhChannel c) {
  switch (c) {
    case BvhChannel::kXposition: case BvhChannel::kXrotation: return Eigen::Vector3d::UnitX();
    case BvhChannel::kYposition: case BvhChannel::kYrotation: return Eigen::Vector3d::UnitY();
    default: return Eigen::Vector3d::UnitZ();
  }
}

int AxisIndex(BvhChannel c) {
  switch (c) {
    case BvhChannel::kXposition: case BvhChannel::kXrotation: return 0;
    case BvhChannel::kYposition: case BvhChannel::kYrotation: return 1;
    default: return 2;
  }
}

// Parses "{ OFFSET .. [CHANNELS ..] (JOINT ..)* [End Site {..}] }" after a joint name.
absl::Status ParseJointBody(Tokenizer& tok, int parent, const std::string& name,
                            bool end_site, int depth, int* channel_count, BvhMotion* motion) {
  SMD_ASSIGN_OR_RETURN(Token open, tok.Next("'{'"));
  if (open.text != "{") {
    return tok.Error(open.line, absl::StrCat("expected '{' after joint '", name, "', found '",
                                             open.text, "'"));
  }
  if (depth > kMaxJointDepth) {
    return tok.Error(open.line, absl::StrCat("joint '", name, "' is nested more than ",
                                             kMaxJointDepth, " levels deep"));
  }
  const int index = static_cast<int>(motion->joints.size());
  motion->joints.push_back({name, parent, {0, 0, 0}, {}, *channel_count, end_site});
  bool has_offset = false;
  // A joint's channels are one run of value columns, and they come before its children's:
  // the columns then follow the joints in file order, which the writers and importers
  // rely on. Real exporters always write them so.
  bool has_channels = false;
  bool has_children = false;
  while (true) {
    SMD_ASSIGN_OR_RETURN(Token t, tok.Next("'}'"));
    if (t.text == "}") break;
    if (t.text == "OFFSET") {
      Eigen::Vector3d offset;
      for (int c = 0; c < 3; ++c) {
        SMD_ASSIGN_OR_RETURN(offset[c], tok.Number("OFFSET value"));
      }
      motion->joints[index].offset = offset;
      has_offset = true;
    } else if (t.text == "CHANNELS") {
      if (end_site) return tok.Error(t.line, "End Site cannot have CHANNELS");
      if (has_channels) {
        return tok.Error(t.line, absl::StrCat("joint '", name, "' has a second CHANNELS line"));
      }
      if (has_children) {
        return tok.Error(t.line, absl::StrCat("CHANNELS of joint '", name,
                                              "' come after its child joints"));
      }
      has_channels = true;
      SMD_ASSIGN_OR_RETURN(double count, tok.Number("channel count"));
      if (count < 0 || count > 6 || count != std::floor(count)) {
        return tok.Error(t.line, "channel count must be 0..6");
      }
      for (int c = 0; c < static_cast<int>(count); ++c) {
        SMD_ASSIGN_OR_RETURN(Token name_token, tok.Next("channel name"));
        absl::StatusOr<BvhChannel> channel = ChannelFromName(name_token.text);
        if (!channel.ok()) {
          return tok.Error(name_token.line, absl::StrCat("unknown channel '", name_token.text, "'"));
        }
        motion->joints[index].channels.push_back(*channel);
      }
      motion->joints[index].first_channel = *channel_count;
      *channel_count += static_cast<int>(count);
    } else if (t.text == "JOINT") {
      if (end_site) return tok.Error(t.line, "End Site cannot have child joints");
      has_children = true;
      SMD_ASSIGN_OR_RETURN(Token child, tok.RestOfLine("joint name"));
      SMD_RETURN_IF_ERROR(ParseJointBody(tok, index, std::string(child.text), false, depth + 1,
                                         channel_count, motion));
    } else if (t.text == "End") {
      SMD_RETURN_IF_ERROR(tok.Expect("Site"));
      has_children = true;
      SMD_RETURN_IF_ERROR(
          ParseJointBody(tok, index, name + "_end", true, depth + 1, channel_count, motion));
    } else {
      return tok.Error(t.line, absl::StrCat("unexpected '", t.text, "' in joint '", name, "'"));
    }
  }
  if (!has_offset) return tok.Error(open.line, absl::StrCat("joint '", name, "' has no OFFSET"));
  return absl::OkStatus();
}

int ChannelCount(const BvhMotion& motion) {
  int count = 0;
  for (const BvhJoint& j : motion.joints) count += static_cast<int>(j.channels.size());
  return count;
}

}  // namespace

int BvhMotion::FindJoint(absl::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

absl::StatusOr<BvhMotion> ParseBvh(absl::string_view text, absl::string_view source) {
  Tokenizer tok(absl::StrSplit(text, '\n'), source);
  BvhMotion motion;
  SMD_RETURN_IF_ERROR(tok.Expect("HIERARCHY"));
  SMD_RETURN_IF_ERROR(tok.Expect("ROOT"));
  SMD_ASSIGN_OR_RETURN(Token root, tok.RestOfLine("root joint name"));
  int channels = 0;
  SMD_RETURN_IF_ERROR(
      ParseJointBody(tok, -1, std::string(root.text), false, /*depth=*/0, &channels, &motion));
  SMD_ASSIGN_OR_RETURN(Token motion_token, tok.Next("MOTION"));
  if (motion_token.text == "ROOT") {
    return tok.Error(motion_token.line, "files with several ROOT hierarchies are not supported");
  }
  if (motion_token.text != "MOTION") {
    return tok.Error(motion_token.line, absl::StrCat("expected 'MOTION', found '", motion_token.text, "'"));
  }
  SMD_RETURN_IF_ERROR(tok.Expect("Frames:"));
  SMD_ASSIGN_OR_RETURN(double frames, tok.Number("frame count"));
  if (frames < 0 || frames != std::floor(frames)) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": frame count must be a whole number"));
  }
  SMD_RETURN_IF_ERROR(tok.Expect("Frame"));
  SMD_RETURN_IF_ERROR(tok.Expect("Time:"));
  SMD_ASSIGN_OR_RETURN(motion.frame_time, tok.Number("frame time"));
  if (motion.frame_time <= 0) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": frame time must be positive"));
  }
  if (motion.frame_time > kMaxFrameTime) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": frame time ", motion.frame_time,
                                                   " s is implausible (at most ", kMaxFrameTime,
                                                   " s)"));
  }

  // One frame per line: a count beyond the lines left is wrong, and is checked before
  // allocating frames x channels values for it.
  const auto& lines = tok.lines();
  const int first_frame_line = tok.NextLine();
  const int64_t lines_left = static_cast<int64_t>(lines.size()) - first_frame_line;
  if (frames > static_cast<double>(lines_left)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: 'Frames: %.0f' but the file has only %d lines after the header", source, frames,
        lines_left));
  }
  const int frame_count = static_cast<int>(frames);
  motion.values.resize(frame_count, channels);
  int frame = 0;
  for (int line = first_frame_line; line < static_cast<int>(lines.size()); ++line) {
    const std::vector<absl::string_view> values =
        absl::StrSplit(lines[line], absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
    if (values.empty()) continue;
    if (frame >= frame_count) {
      return tok.Error(line + 1, absl::StrCat("more frame lines than 'Frames: ", frame_count, "'"));
    }
    if (static_cast<int>(values.size()) != channels) {
      return tok.Error(line + 1, absl::StrCat("frame ", frame, " has ", values.size(),
                                              " values, the hierarchy has ", channels, " channels"));
    }
    for (int c = 0; c < channels; ++c) {
      double v;
      if (!internal::ParseDouble(values[c], &v)) {
        return tok.Error(line + 1, absl::StrCat("malformed value '", values[c], "'"));
      }
      if (!std::isfinite(v)) return tok.Error(line + 1, "value is not finite");
      motion.values(frame, c) = v;
    }
    ++frame;
  }
  if (frame != frame_count) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": 'Frames: ", frame_count,
                                                   "' but the file has ", frame, " frame lines"));
  }
  return motion;
}

absl::StatusOr<BvhMotion> ReadBvh(const std::string& path) {
  SMD_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseBvh(text, path);
}

Eigen::Quaterniond BvhLocalRotation(const BvhMotion& motion, int frame, int joint) {
  const BvhJoint& j = motion.joints[joint];
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (size_t c = 0; c < j.channels.size(); ++c) {
    if (!IsRotation(j.channels[c])) continue;
    const double angle = motion.values(frame, j.first_channel + static_cast<int>(c)) * kDegrees;
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, Axis(j.channels[c])));
  }
  return q;
}

Eigen::Vector3d BvhLocalTranslation(const BvhMotion& motion, int frame, int joint) {
  const BvhJoint& j = motion.joints[joint];
  Eigen::Vector3d t = j.offset;
  for (size_t c = 0; c < j.channels.size(); ++c) {
    if (IsRotation(j.channels[c])) continue;
    t[AxisIndex(j.channels[c])] = motion.values(frame, j.first_channel + static_cast<int>(c));
  }
  return t;
}

std::vector<Eigen::Quaterniond> BvhGlobalRotations(const BvhMotion& motion, int frame) {
  std::vector<Eigen::Quaterniond> global(motion.joints.size());
  for (size_t i = 0; i < motion.joints.size(); ++i) {
    const Eigen::Quaterniond local = BvhLocalRotation(motion, frame, static_cast<int>(i));
    const int parent = motion.joints[i].parent;
    global[i] = parent < 0 ? local : global[parent] * local;
  }
  return global;
}

std::vector<Eigen::Vector3d> BvhGlobalPositions(const BvhMotion& motion, int frame) {
  const std::vector<Eigen::Quaterniond> rotations = BvhGlobalRotations(motion, frame);
  std::vector<Eigen::Vector3d> positions(motion.joints.size());
  for (size_t i = 0; i < motion.joints.size(); ++i) {
    const Eigen::Vector3d local = BvhLocalTranslation(motion, frame, static_cast<int>(i));
    const int parent = motion.joints[i].parent;
    positions[i] = parent < 0 ? local : positions[parent] + rotations[parent] * local;
  }
  return positions;
}

BvhMotion DropFirstFrames(const BvhMotion& motion, int count) {
  BvhMotion out = motion;
  out.values = motion.values.bottomRows(motion.num_frames() - count);
  return out;
}

BvhMotion ResampleBvh(const BvhMotion& motion, double fps) {
  const int in_frames = motion.num_frames();
  const double duration = (in_frames - 1) * motion.frame_time;
  const int out_frames = 1 + static_cast<int>(std::floor(duration * fps + 1e-9));
  BvhMotion out = motion;
  out.frame_time = 1.0 / fps;
  out.values.resize(out_frames, ChannelCount(motion));
  for (int f = 0; f < out_frames; ++f) {
    const double source = std::min(f / fps / motion.frame_time, double(in_frames - 1));
    const int a = static_cast<int>(std::floor(source));
    const int b = std::min(a + 1, in_frames - 1);
    const double t = source - a;
    for (size_t ji = 0; ji < motion.joints.size(); ++ji) {
      const BvhJoint& j = motion.joints[ji];
      std::vector<int> rotation_channels;
      for (size_t c = 0; c < j.channels.size(); ++c) {
        const int col = j.first_channel + static_cast<int>(c);
        if (IsRotation(j.channels[c])) {
          rotation_channels.push_back(static_cast<int>(c));
        } else {
          out.values(f, col) = (1 - t) * motion.values(a, col) + t * motion.values(b, col);
        }
      }
      if (rotation_channels.empty()) continue;
      const bool three_axes =
          rotation_channels.size() == 3 &&
          AxisIndex(j.channels[rotation_channels[0]]) != AxisIndex(j.channels[rotation_channels[1]]) &&
          AxisIndex(j.channels[rotation_channels[1]]) != AxisIndex(j.channels[rotation_channels[2]]) &&
          AxisIndex(j.channels[rotation_channels[0]]) != AxisIndex(j.channels[rotation_channels[2]]);
      if (!three_axes) {
        // Fewer than three distinct axes cannot re-encode a slerped rotation: lerp angles.
        for (int c : rotation_channels) {
          const int col = j.first_channel + c;
          out.values(f, col) = (1 - t) * motion.values(a, col) + t * motion.values(b, col);
        }
        continue;
      }
      const Eigen::Quaterniond qa = BvhLocalRotation(motion, a, static_cast<int>(ji));
      const Eigen::Quaterniond qb = BvhLocalRotation(motion, b, static_cast<int>(ji));
      const Eigen::Matrix3d r = qa.slerp(t, qb).toRotationMatrix();
      const Eigen::Vector3d angles =
          r.eulerAngles(AxisIndex(j.channels[rotation_channels[0]]),
                        AxisIndex(j.channels[rotation_channels[1]]),
                        AxisIndex(j.channels[rotation_channels[2]]));
      for (int i = 0; i < 3; ++i) {
        out.values(f, j.first_channel + rotation_channels[i]) = angles[i] / kDegrees;
      }
    }
  }
  return out;
}

}  // namespace smd
