// src/app/checkpoint.h — a render's resume state: the film's exact per-pixel double sums
// and sample counts, with the fields that must match for `glint render --resume` to
// continue it (scene, its contents' hash, defines, seed, spp target, film, crop, ...).
// Stored beside the output as `<output>.checkpoint`, written atomically (temp + rename).
#pragma once

#include <glint/render/film.h>

#include <map>
#include <string>

namespace glint::app {

// `<output>.checkpoint`.
std::string checkpoint_path(const std::string& output);

// 64-bit FNV-1a of a file's bytes, as 16 hex digits (the scene file's identity).
std::string file_hash(const std::string& path);

struct Checkpoint {
  std::map<std::string, std::string> fields;  // no '=' or '\n' in keys; values escaped on disk
  Film film{0, 0, 0, 0};
};

// Atomic; throws glint::Error naming the path.
void write_checkpoint(const std::string& path, const std::map<std::string, std::string>& fields,
                      const Film& film);

// Throws glint::Error naming the path for a missing, truncated or foreign file.
Checkpoint read_checkpoint(const std::string& path);

// Throws glint::Error naming the first field whose value differs between the checkpoint
// and `expected` (the fields of the run that wants to resume it).
void check_checkpoint_matches(const std::string& path, const Checkpoint& checkpoint,
                              const std::map<std::string, std::string>& expected);

}  // namespace glint::app
