#!/usr/bin/env bash
# The lessons (lessons/README.md): GET /api/lessons lists the repository's lessons with their
# goals; GET /api/lessons/{id} gives one with each run's complete config (which POST /api/runs
# flies as it is) and each knob's value; an unknown id is a 404; a broken lesson file is left out,
# named with its field in the list's problems and on stderr, and the server serves the others.
source "$(dirname "$0")/lib.sh"

# The repository's lessons, all valid.
start_server --lessons "$ROOT/lessons"
req GET /api/lessons
expect 200 "GET /api/lessons"
n=$(find "$ROOT/lessons" -maxdepth 1 -name '*.json' | wc -l)
check "every lesson file is listed ($n)" jq -e --argjson n "$n" '(.lessons | length) == $n and .problems == []' "$TMP/body"
check "at least six lessons" jq -e '(.lessons | length) >= 6' "$TMP/body"
check "each with id, title, goal, in order" jq -e '
  all(.lessons[]; (.id | test("^[a-z0-9][a-z0-9_-]*$")) and (.title | length) > 0 and (.goal | length) > 40)
  and ([.lessons[].order] == ([.lessons[].order] | sort))' "$TMP/body"
for id in pid-vs-it2 gust rotor-lost mass-adaptation footprint estimation-fdi; do
  check "lesson $id listed" jq -e --arg id "$id" 'any(.lessons[]; .id == $id)' "$TMP/body"
done
req GET /api/lessons/footprint
expect 200 "GET /api/lessons/footprint"
check "the file's fields, the id, three questions" jq -e '
  .id == "footprint" and (.questions | length) == 3 and (.watch | index("internals")) != null and (.runs | length) == 4' "$TMP/body"
check "each run complete: the file's scenario and controller, every field filled" jq -e '
  all(.runs[]; .complete.scenario == .config.scenario and .complete.controller.type == .config.controller.type
      and (.complete.plant.mass | type) == "number")
  and ([.runs[].complete.controller.fou] == ["scaled", "scaled", "uncertain_sigma", "uncertain_mean"])' "$TMP/body"
check "each knob's value read from its run's complete config" jq -e '
  . as $l | all(.knobs[]; . as $k | ($l.runs[] | select(.key == $k.run) | .complete.controller.fou_delta) == $k.value)' "$TMP/body"
# A run's complete config is what the server flies, as it is.
jq -c '.runs[1].complete | .duration = 3' "$TMP/body" >"$TMP/run.json"
post_json /api/runs "$(cat "$TMP/run.json")"
expect 201 "POST /api/runs with a lesson run's complete config"
check "it flies the lesson's controller" jq -e '.config.controller.type == "it2_adaptive" and .config.scenario == "paper"' "$TMP/body"
req GET /api/lessons/no-such-lesson
expect_problem 404 "an unknown lesson"
check "the 404 names the lesson" jq -e '.detail | contains("no-such-lesson")' "$TMP/body"
req GET /api/lessons/gust/more
expect_problem 404 "a path below a lesson"
stop_server

# A folder with one good lesson and broken ones: the good one is served, each broken one named.
mkdir -p "$TMP/lessons"
cp "$ROOT/lessons/gust.json" "$TMP/lessons/"
jq '.runs[0].config.controller.typo = 1' "$ROOT/lessons/gust.json" >"$TMP/lessons/bad-field.json"
jq '.questions[1].answer = "max {it2.metrics.max_abs_error.y|furlong} and {pidd.metrics.rmse.y|mm}"' \
  "$ROOT/lessons/gust.json" >"$TMP/lessons/bad-template.json"
jq '.questions |= .[0:2] | .knobs[0].pointer = "/controller/pid/nope"' "$ROOT/lessons/gust.json" >"$TMP/lessons/bad-shape.json"
printf '{"title": "half a file",' >"$TMP/lessons/bad-json.json"
start_server --lessons "$TMP/lessons"
req GET /api/lessons
expect 200 "GET /api/lessons with broken files"
check "only the good lesson is listed" jq -e '[.lessons[].id] == ["gust"]' "$TMP/body"
check "an unknown config field, by its pointer" jq -e 'any(.problems[]; .file == "bad-field.json"
  and .pointer == "/runs/0/config/controller/typo" and (.detail | test("unknown")))' "$TMP/body"
check "a unit not in the table" jq -e 'any(.problems[]; .file == "bad-template.json"
  and .pointer == "/questions/1/answer" and (.detail | contains("furlong")))' "$TMP/body"
check "a run the lesson does not have" jq -e 'any(.problems[]; .file == "bad-template.json"
  and (.detail | contains("\"pidd\" is not a run")))' "$TMP/body"
check "two questions instead of three" jq -e 'any(.problems[]; .file == "bad-shape.json" and .pointer == "/questions"
  and (.detail | contains("exactly 3")))' "$TMP/body"
check "a knob naming no field" jq -e 'any(.problems[]; .file == "bad-shape.json" and .pointer == "/knobs/0/pointer")' "$TMP/body"
check "a file that is not JSON" jq -e 'any(.problems[]; .file == "bad-json.json" and (.detail | startswith("is not JSON")))' "$TMP/body"
req GET /api/lessons/bad-field
expect_problem 404 "a broken lesson is not served"
req GET /api/lessons/gust
expect 200 "the good lesson beside the broken ones"
check "the log names each broken file and field" grep -q 'lesson left out: bad-field.json /runs/0/config/controller/typo' "$TMP/server.log"
check "the log names the file that is not JSON" grep -q 'lesson left out: bad-json.json' "$TMP/server.log"
server_alive "broken lessons"
stop_server

# No lessons folder: no lessons, no problem, the server up.
start_server --lessons "$TMP/none"
req GET /api/lessons
expect 200 "GET /api/lessons without a folder"
check "none" jq -e '.lessons == [] and .problems == []' "$TMP/body"
check "the start-up line says the folder is missing" grep -q "0 lessons from $TMP/none: missing" "$TMP/server.log"
stop_server
finish
