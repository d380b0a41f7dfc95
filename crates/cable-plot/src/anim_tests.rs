//! Unit tests of `animation.gif`: each frame as drawn afresh, and the time
//! as plotters draws it.

use super::*;
use crate::bed::Bed;

/// A cable of 20 links swinging and bending, its tip moving.
fn swinging() -> RunData {
    let (nodes, rows) = (21, 81);
    let t: Vec<f64> = (0..rows).map(|i| i as f64 * 0.05).collect();
    let mut positions = Vec::new();
    for &t in &t {
        let (mut x, mut z) = (0.0, 0.0);
        for k in 0..nodes {
            positions.extend([x, z]);
            let a = (-90.0 + 70.0 * (1.3 * t).sin() * (k as f64 / 20.0 + 0.2)).to_radians();
            (x, z) = (x + 5.0 * a.cos(), z + 5.0 * a.sin());
        }
    }
    RunData {
        name: "swing".into(),
        end: End::Free,
        status: None,
        frame_dt_recorded: Some(0.05),
        t,
        nodes,
        positions,
        series: crate::data::Series::default(),
        seabed: None,
    }
}

/// The frames of a GIF as a viewer shows them, in RGB.
fn shown_frames(bytes: &[u8]) -> Vec<Vec<u8>> {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options.read_info(bytes).unwrap();
    let w = usize::from(decoder.width());
    let palette = decoder.global_palette().unwrap().to_vec();
    let mut canvas = vec![0u8; w * usize::from(decoder.height()) * 3];
    let mut frames = Vec::new();
    while let Some(f) = decoder.read_next_frame().unwrap() {
        let fw = usize::from(f.width);
        for (i, &index) in f.buffer.iter().enumerate() {
            if Some(index) != f.transparent {
                let (x, y) = (usize::from(f.left) + i % fw, usize::from(f.top) + i / fw);
                let p = 3 * usize::from(index);
                canvas[3 * (y * w + x)..3 * (y * w + x) + 3].copy_from_slice(&palette[p..p + 3]);
            }
        }
        frames.push(canvas.clone());
    }
    frames
}

#[test]
fn each_frame_is_the_picture_drawn_afresh() {
    each_frame_is_drawn_afresh(swinging());
}

#[test]
fn each_frame_is_drawn_afresh_with_the_seabed_and_a_touchdown_that_comes_and_goes() {
    // A bed 80 m down, sloping up to +x, that the swinging cable reaches
    // into in some frames, at nodes that change, and clears in others.
    let mut run = swinging();
    let bed = Bed {
        depth: 80.0,
        slope: [0.1, 0.0],
    };
    run.seabed = Some(bed);
    let all: Vec<usize> = (0..run.rows()).collect();
    let touchdowns = run.touchdowns(&all);
    let mut seen: Vec<Option<usize>> = touchdowns.clone();
    seen.sort();
    seen.dedup();
    assert!(
        seen.contains(&None) && seen.len() >= 4,
        "the touchdown should come, move and go: {seen:?}"
    );
    each_frame_is_drawn_afresh(run);
}

/// Every frame of the GIF of `run` as shown (each over the last) equals
/// the picture drawn afresh on the background.
fn each_frame_is_drawn_afresh(run: RunData) {
    style::register_fonts();
    let all: Vec<usize> = (0..run.rows()).collect();
    let touchdowns = run.touchdowns(&all);
    let opts = PlotOptions {
        gif_size: (320, 240),
        gif_fps: 20.0,
        ..PlotOptions::default()
    };
    let out = render(&run, &opts, &|_| {}).unwrap();
    let shown = shown_frames(&out.bytes);
    let (animation, rows) = plan(&run, &opts);
    assert_eq!(shown.len(), rows.len());
    assert!(rows.len() > 40);
    // The ground under the bed in every frame, and the touchdown marker in
    // those that have one; neither without a bed.
    let count = |frame: &[u8], c: RGBColor| {
        frame
            .chunks_exact(3)
            .filter(|p| *p == [c.0, c.1, c.2])
            .count()
    };
    for (k, &row) in rows.iter().enumerate() {
        let ground = count(&shown[k], colour::SEABED);
        let marker = count(&shown[k], colour::TOUCHDOWN);
        if run.seabed.is_some() {
            assert!(ground > 2000, "frame {k}: {ground} pixels of ground");
            // (At the tip, the terminal mass is drawn over it.)
            let visible = touchdowns[row].is_some_and(|n| n + 1 < run.nodes);
            assert_eq!(visible, marker > 20, "frame {k}: {marker}");
        } else {
            assert_eq!((ground, marker), (0, 0), "frame {k}");
        }
    }
    if run.seabed.is_some() {
        let marked = rows
            .iter()
            .filter(|&&r| touchdowns[r].is_some_and(|n| n + 1 < run.nodes))
            .count();
        assert!(marked > 5, "only {marked} frames with a touchdown marked");
    }
    let palette = Palette::new();
    let (mut background, layout) = background(&run, &animation, &opts).unwrap();
    let mut time = Label::new();
    for (k, &row) in rows.iter().enumerate() {
        if k > 0 {
            let (from, to) = (run.tip(rows[k - 1]), run.tip(row));
            draw_trail(&mut background, &layout, from, to).unwrap();
        }
        let mut afresh = background.clone();
        draw_frame(
            &run,
            row,
            touchdowns[row],
            &mut afresh,
            &layout,
            &mut Vec::new(),
        )
        .unwrap();
        let label = Layout::label(run.t[row]);
        let width = time.width(&label).unwrap();
        time.draw(
            &mut afresh,
            opts.gif_size,
            &label,
            width,
            (layout.time_x, TIME_TOP),
        )
        .unwrap();
        for p in afresh.chunks_exact_mut(3) {
            let i = 3 * usize::from(palette.index(p[0], p[1], p[2]));
            p.copy_from_slice(&palette.rgb[i..i + 3]);
        }
        let differ = afresh
            .chunks(3)
            .zip(shown[k].chunks(3))
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            differ, 0,
            "frame {k}: {differ} pixels differ from the picture drawn afresh"
        );
    }
}

#[test]
fn the_time_is_drawn_as_plotters_draws_it() {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    style::register_fonts();
    let (w, h) = (220u32, 30u32);
    let mut label = Label::new();
    for t in [0.0, 0.08, 7.89, 9.96, 10.0, 123.45, -1.5, 1234.56, 30.0] {
        let text = Layout::label(t);
        let width = label.width(&text).unwrap();
        for background in [255u8, 180] {
            let blank = vec![background; (w * h * 3) as usize];
            let mut ours = blank.clone();
            label
                .draw(&mut ours, (w, h), &text, width, (110, TIME_TOP))
                .unwrap();
            let mut theirs = blank.clone();
            let root = BitMapBackend::with_buffer(&mut theirs, (w, h)).into_drawing_area();
            let font = TextStyle::from(style::bold(17.0)).pos(Pos::new(HPos::Center, VPos::Top));
            root.draw(&Text::new(text.clone(), (110, TIME_TOP), font))
                .unwrap();
            root.present().unwrap();
            drop(root);
            assert!(ours != blank, "{text}: nothing drawn");
            assert!(
                ours == theirs,
                "{text} on {background}: not as plotters draws it"
            );
        }
    }
}
