#pragma once
// MOTChallenge text: one line per head and frame, `frame,id,left,top,width,height,conf,x,y,z`,
// frames numbered from 1. Here x, y, z carry the head centre in mm (-1 -1 -1 when unknown).

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "heed/scoring/sequence.h"

namespace heed::scoring {

struct MotRecord {
  int frame = 1;  ///< from 1
  int id = 0;
  Box2d box_px;
  double confidence = 1.0;
  Eigen::Vector3d p_WoH_W_mm = Eigen::Vector3d::Constant(-1.0);  ///< the x, y, z columns
};

/// Parses MOTChallenge text. Blank lines are skipped; fields may be padded with spaces; CRLF
/// endings are accepted. Throws std::runtime_error "<source_name>:<line>: <what>" if a line does
/// not have exactly 10 fields, a field is not a number (frame and id: integers, frame >= 1), a
/// value is not finite, width or height is negative, or a (frame, id) pair repeats.
std::vector<MotRecord> ParseMot(std::istream& in, const std::string& source_name);

/// Reads a file with ParseMot; throws std::runtime_error naming the file if it cannot be read.
std::vector<MotRecord> ReadMotFile(const std::filesystem::path& path);

/// Writes one line per record, numbers in their shortest exact decimal form (reads back
/// bit-identical). Throws std::invalid_argument for records ParseMot would reject.
void WriteMot(std::ostream& out, const std::vector<MotRecord>& records);
/// The same for records that follow first_index others of one file (written as frames come):
/// a record's error names its index in the whole file.
void WriteMot(std::ostream& out, const std::vector<MotRecord>& records, std::size_t first_index);

/// Throws std::runtime_error naming the file if it cannot be written.
void WriteMotFile(const std::filesystem::path& path, const std::vector<MotRecord>& records);

/// Groups records into num_frames frames (record order kept within a frame). Throws
/// std::invalid_argument if a record's frame is outside [1, num_frames] or a (frame, id) repeats.
HeadSequence ToSequence(const std::vector<MotRecord>& records, int num_frames);

/// The records of a sequence, frame by frame.
std::vector<MotRecord> ToMotRecords(const HeadSequence& sequence);
/// The records of one frame's heads, numbered `frame_number` (MOTChallenge: from 1).
std::vector<MotRecord> ToMotRecords(int frame_number, const std::vector<HeadObservation>& heads);

}  // namespace heed::scoring
