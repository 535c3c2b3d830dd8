-- bodies.lua: a wrk script that cycles through POST bodies read from a file (one JSON document
-- per line, path in NG_BODIES) or, without it, through random 3x3 matrix games, so that
-- consecutive requests differ. Prints requests/s, latency percentiles and errors when done.
local bodies = {}
local next_body = 1

local function random_matrices(count)
  math.randomseed(12345)
  for i = 1, count do
    local rows = {}
    for r = 1, 3 do
      local cells = {}
      for c = 1, 3 do
        cells[c] = string.format("%.3f", math.random() * 10 - 5)
      end
      rows[r] = "[" .. table.concat(cells, ",") .. "]"
    end
    bodies[i] = '{"payoffs":[' .. table.concat(rows, ",") .. "]}"
  end
end

local path = os.getenv("NG_BODIES")
if path and path ~= "" then
  for line in io.lines(path) do
    if #line > 0 then
      bodies[#bodies + 1] = line
    end
  end
else
  random_matrices(1024)
end

wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.path = os.getenv("NG_PATH") or "/v1/matrix-games/solve"

function setup(thread)
  -- Threads start at different offsets so they do not send the same sequence.
  thread:set("offset", math.random(#bodies))
end

function init(args)
  next_body = (offset or 1)
end

function request()
  local body = bodies[next_body]
  next_body = next_body % #bodies + 1
  return wrk.format(nil, nil, nil, body)
end

function done(summary, latency, requests)
  local s = summary.duration / 1e6
  local e = summary.errors
  local errors = e.connect + e.read + e.write + e.status + e.timeout
  io.write(string.format("requests      %d in %.2f s\n", summary.requests, s))
  io.write(string.format("requests/s    %.0f\n", summary.requests / s))
  for _, p in ipairs({50, 90, 99, 99.9}) do
    io.write(string.format("latency p%-5s %.2f ms\n", tostring(p), latency:percentile(p) / 1000))
  end
  io.write(string.format("latency max   %.2f ms\n", latency.max / 1000))
  io.write(string.format("errors        %d (connect %d, read %d, write %d, non-2xx %d, timeout %d)\n",
    errors, e.connect, e.read, e.write, e.status, e.timeout))
end
