# The 3D run viewer (viewer/README.md): the page bundled with esbuild from
# npm packages, `make view LOG=...` and `make video LOG=...`.

VIEWER_PAGE := $(BUILD)/viewer
VIEWER_SRC  := $(wildcard viewer/src/*.js) viewer/src/index.html
VIEWER_NODE := viewer/node_modules/.package-lock.json
VIEW_PORT   ?= 8765
VIEW_DIR    ?= $(dir $(LOG))view
VIDEO_OUT   ?= $(dir $(LOG))run.mp4
VIDEO_ARGS  ?=

.PHONY: viewer-page view video video-reconf bench-viewer viewer-log-given

$(VIEWER_NODE): viewer/package.json viewer/package-lock.json
	@echo "NPM  viewer (npm ci)"
	$(Q)cd viewer && npm ci --no-audit --no-fund --loglevel=error
	$(Q)touch $@

$(VIEWER_PAGE)/viewer.js: $(VIEWER_SRC) $(VIEWER_NODE)
	@mkdir -p $(@D)
	@echo "JS   $@"
	$(Q)viewer/node_modules/.bin/esbuild viewer/src/main.js --bundle --minify --format=iife \
	  --target=es2020 --log-level=warning --outfile=$@

$(VIEWER_PAGE)/index.html: viewer/src/index.html
	@mkdir -p $(@D)
	$(Q)cp $< $@

viewer-page: $(VIEWER_PAGE)/viewer.js $(VIEWER_PAGE)/index.html

# The end-to-end test (tests/python/viewer/test_viewer_e2e.py) loads the built page.
test-py test-build: viewer-page

viewer-log-given:
	@test -n "$(LOG)" || { echo "error: no log given (fix: give LOG=runs/crawler/run.lcmlog)" >&2; exit 2; }
	@test -f "$(LOG)" || { echo "error: $(LOG): no such log file (fix: make run, or give LOG=path/to/run.lcmlog)" >&2; exit 2; }

view: deps
	@$(MAKE) --no-print-directory viewer-log-given sim_host lcm-types viewer-page
	$(PY) viewer/convert_log.py "$(LOG)" --out "$(VIEW_DIR)"
	$(PY) viewer/serve.py "$(VIEW_DIR)" --page $(VIEWER_PAGE) --port $(VIEW_PORT)

video: deps
	@$(MAKE) --no-print-directory viewer-log-given sim_host lcm-types viewer-page
	$(PY) viewer/convert_log.py "$(LOG)" --out "$(VIEW_DIR)"
	$(PY) viewer/make_video.py "$(VIEW_DIR)" --page $(VIEWER_PAGE) --out "$(VIDEO_OUT)" $(VIDEO_ARGS)

# The self-reconfiguration as a video in one command: a short run of the
# crawler that carries out robots/sequences/crawler-to-quadruped.yaml from
# t = 7 s, then t = 5..19 s of it at 2x (turns, the latch closing in green,
# the robot tipping onto its four legs). RECONF_VIDEO=... for another file.
RECONF_RUN   ?= runs/reconf
RECONF_VIDEO ?= $(RECONF_RUN)/reconfiguration.mp4
video-reconf: deps
	@$(MAKE) --no-print-directory fmus sim_host lcm-types viewer-page
	$(SH_BIN) --experiment viewer/experiments/crawler-reconfiguration.yaml --out $(RECONF_RUN) \
	  --overwrite --quiet
	$(PY) viewer/convert_log.py $(RECONF_RUN)/run.lcmlog --out $(RECONF_RUN)/view
	$(PY) viewer/make_video.py $(RECONF_RUN)/view --page $(VIEWER_PAGE) --out $(RECONF_VIDEO) \
	  --start 5 --duration 14 --speed 2 --size 960x540

# Open and play timings on the large log: a two-hour M-TRAN walker trial
# (made first if missing; seed 1 of this experiment ends early in a physics
# failure, seed 2 runs the full 4800 iterations).
BENCH_VIEW_LOG ?= runs/mtran-2h/run.lcmlog
bench-viewer: deps
	@$(MAKE) --no-print-directory fmus sim_host lcm-types viewer-page
	@test -f $(BENCH_VIEW_LOG) || nice $(SH_BIN) --experiment viewer/experiments/mtran-walker-2h.yaml \
	  --seed 2 --out $(dir $(BENCH_VIEW_LOG)) --quiet
	$(PY) viewer/bench_viewer.py $(BENCH_VIEW_LOG) --page $(VIEWER_PAGE)
	$(PY) viewer/bench_viewer.py $(BENCH_VIEW_LOG) --page $(VIEWER_PAGE) --sync --speeds 10 --play 5

bench: bench-viewer
