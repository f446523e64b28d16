#pragma once
// Loading a track by built-in name, track JSON file or real-circuit CSV.
#include <string>
#include <vector>

#include "tracks/track.h"

namespace tracks {

// "skidpad" etc. -> data/tracks/<name>.json; "*.json" -> that file; "*.csv" -> a real circuit
// (tracks/csv_import.h). Throws esplab::LoadError (file, key path or line, reason).
Track loadTrack(const std::string& name_or_path);

// Names of the built-in tracks (the data/tracks/*.json files), sorted.
std::vector<std::string> builtInTrackNames();

// Directory of the built-in track files (ESPLAB_DATA_DIR/tracks).
std::string builtInTrackDir();

}  // namespace tracks
