# scripts/grid/phases/evaluate.sh: the BFM of the frames (icgrid bfm: bfm.txt, bfm.csv,
# plots), and the video (ffmpeg), again when a frame is newer.
# shellcheck shell=bash

phase_evaluate() {

    t0=$(now)
    frames_glob=("$out"/frames/frame_*.exr)
    eval_needed=0
    for f in bfm.txt bfm.csv bfm.png bfm_tiles.png; do
        [[ -s $out/$f ]] || eval_needed=1
    done
    if ((!eval_needed)) && [[ -n $(find "$out/frames" -name 'frame_*.exr' -newer "$out/bfm.txt" -print -quit) ]]; then
        eval_needed=1
    fi
    # the region the BFM was measured over: another one means measuring again
    if [[ $(cat "$out/bfm.region" 2>/dev/null) != "$bfm_region" ]]; then
        eval_needed=1
    fi
    region_args=()
    [[ -z $bfm_region ]] || read -r -a region_args <<<"--region $bfm_region"
    eval_label="evaluate: BFM"
    if ((eval_needed)); then
        printf '%s ...' "$eval_label"
        if ! "$icgrid" bfm "${region_args[@]}" --csv "$out/bfm.csv" --plot "$out/bfm.png" --heatmap "$out/bfm_tiles.png" \
            "${frames_glob[@]}" >"$out/bfm.txt.tmp.$$" 2>"$out/logs/bfm.log"; then
            rm -f "$out/bfm.txt.tmp.$$"
            echo " failed" >&2
            echo "pipeline: evaluate job bfm failed; its log: $out/logs/bfm.log" >&2
            tail -n 5 "$out/logs/bfm.log" | sed 's/^/    | /' >&2
            exit 1
        fi
        mv -f "$out/bfm.txt.tmp.$$" "$out/bfm.txt"
        printf '%s' "$bfm_region" >"$out/bfm.region.tmp.$$" && mv -f "$out/bfm.region.tmp.$$" "$out/bfm.region"
        eval_label=" done"
    else
        printf '%s: up to date' "$eval_label"
        eval_label=""
    fi
    video_note=""
    if command -v ffmpeg >/dev/null; then
        if [[ ! -s $out/walk.mp4 ]] || [[ -n $(find "$out/png" -name 'frame_*.png' -newer "$out/walk.mp4" -print -quit) ]]; then
            printf '%s; video ...' "$eval_label"
            if ! ffmpeg -nostdin -y -loglevel error -framerate 24 -i "$out/png/frame_%04d.png" -pix_fmt yuv420p \
                -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' "$out/walk.tmp.$$.mp4" >"$out/logs/ffmpeg.log" 2>&1; then
                rm -f "$out/walk.tmp.$$.mp4"
                echo " failed" >&2
                echo "pipeline: evaluate job video (ffmpeg) failed; its log: $out/logs/ffmpeg.log" >&2
                tail -n 5 "$out/logs/ffmpeg.log" | sed 's/^/    | /' >&2
                exit 1
            fi
            mv -f "$out/walk.tmp.$$.mp4" "$out/walk.mp4"
            eval_label=" done"
        else
            printf '%s; video up to date' "$eval_label"
            eval_label=""
        fi
    else
        video_note="(no video: ffmpeg is not installed)"
    fi
    wall[evaluate]=$(elapsed "$t0" "$(now)")
    echo "$eval_label, ${wall[evaluate]} s"

    run_seconds=$(elapsed "$run_t0" "$(now)")
}
