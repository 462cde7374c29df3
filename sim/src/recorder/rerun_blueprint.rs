//! A [`Layout`] as a Rerun blueprint, sent inside the recording (issue 13). Built from the
//! blueprint archetypes directly rather than with `rerun::blueprint`'s builder, which in 0.36 has
//! no events (text log) view and no way to set a plot's time axis: the plots here show the whole
//! flight (`TimeAxis` view range −∞…+∞) instead of the viewer's ±30 s window around the cursor.
//! Ids are derived from the position in the layout, so the same layout gives the same
//! blueprint.

use super::layout::Layout;
use rerun::external::re_sdk_types::blueprint::archetypes::{
    ContainerBlueprint, TimeAxis, ViewBlueprint, ViewContents, ViewportBlueprint,
};
use rerun::external::re_sdk_types::blueprint::components::{
    ActiveTab, AutoLayout, AutoViews, ColumnShare, ContainerKind, GridColumns, IncludedContent,
    QueryExpression, RootContainer, RowShare, ViewClass,
};
use rerun::external::re_sdk_types::components::Name;
use rerun::external::re_sdk_types::datatypes::{
    Bool, Float32, TimeRange, TimeRangeBoundary, UInt32, Uuid,
};
use rerun::{RecordingStream, RecordingStreamBuilder, RecordingStreamResult};

/// A deterministic id (UUID text) for the `n`-th node of a layout.
fn node_id(n: u32) -> String {
    let v: u128 = 0x766f_6c74_7761_6b65_0000_0000_0000_0000 | u128::from(n);
    format!(
        "{:08x}-{:04x}-{:04x}-{:04x}-{:012x}",
        (v >> 96) as u32,
        (v >> 80) as u16,
        (v >> 64) as u16,
        (v >> 48) as u16,
        v & 0xffff_ffff_ffff
    )
}

struct Writer<'a> {
    bp: &'a RecordingStream,
    next: u32,
}

impl Writer<'_> {
    /// Log `node` and its children; return its blueprint path.
    fn node(&mut self, node: &Layout, name: Option<&str>) -> RecordingStreamResult<String> {
        let id = node_id(self.next);
        self.next += 1;
        let view = |class: &str, display: &str, origin: &str, contents: Vec<String>| {
            (
                ViewBlueprint::new(ViewClass(class.into()))
                    .with_display_name(Name(display.into()))
                    .with_space_origin(origin),
                ViewContents::new(contents.into_iter().map(|q| QueryExpression(q.into()))),
            )
        };
        let (path, view_parts) = match node {
            Layout::Scene3d { name, origin } => (
                format!("view/{id}"),
                Some(view("3D", name, origin, vec!["$origin/**".into()])),
            ),
            Layout::Events { name, origin } => (
                format!("view/{id}"),
                Some(view("TextLog", name, origin, vec!["$origin/**".into()])),
            ),
            Layout::Plot { name, series } => (
                format!("view/{id}"),
                Some(view(
                    "TimeSeries",
                    name,
                    "/",
                    series.iter().map(|s| format!("+ /{s}")).collect(),
                )),
            ),
            _ => (format!("container/{id}"), None),
        };
        if let Some((arch, contents)) = view_parts {
            self.bp.log(format!("{path}/ViewContents"), &contents)?;
            self.bp.log(path.as_str(), &arch)?;
            if matches!(node, Layout::Plot { .. }) {
                let whole = TimeRange {
                    start: TimeRangeBoundary::Infinite,
                    end: TimeRangeBoundary::Infinite,
                };
                self.bp.log(
                    format!("{path}/TimeAxis"),
                    &TimeAxis::new().with_view_range(whole),
                )?;
            }
            return Ok(path);
        }
        let (kind, children, names): (ContainerKind, Vec<&Layout>, Vec<Option<&str>>) = match node {
            Layout::Row { children, .. } => (
                ContainerKind::Horizontal,
                children.iter().collect(),
                vec![None; children.len()],
            ),
            Layout::Column { children, .. } => (
                ContainerKind::Vertical,
                children.iter().collect(),
                vec![None; children.len()],
            ),
            Layout::Grid { children, .. } => (
                ContainerKind::Grid,
                children.iter().collect(),
                vec![None; children.len()],
            ),
            Layout::Tabs { tabs } => (
                ContainerKind::Tabs,
                tabs.iter().map(|(_, l)| l).collect(),
                tabs.iter().map(|(n, _)| Some(n.as_str())).collect(),
            ),
            _ => unreachable!("views returned above"),
        };
        let mut paths = Vec::new();
        for (c, n) in children.into_iter().zip(names) {
            paths.push(self.node(c, n)?);
        }
        let mut arch = ContainerBlueprint::new(kind)
            .with_contents(paths.iter().map(|p| IncludedContent(p.as_str().into())));
        if let Some(n) = name {
            arch = arch.with_display_name(Name(n.into()));
        }
        match node {
            Layout::Row { shares, .. } if !shares.is_empty() => {
                arch = arch.with_col_shares(shares.iter().map(|s| ColumnShare(Float32(*s))));
            }
            Layout::Column { shares, .. } if !shares.is_empty() => {
                arch = arch.with_row_shares(shares.iter().map(|s| RowShare(Float32(*s))));
            }
            Layout::Grid { columns, .. } => {
                arch = arch.with_grid_columns(GridColumns(UInt32(*columns)));
            }
            Layout::Tabs { .. } if !paths.is_empty() => {
                arch = arch.with_active_tab(ActiveTab(paths[0].as_str().into()));
            }
            _ => {}
        }
        self.bp.log(path.as_str(), &arch)?;
        Ok(path)
    }
}

/// Send `layout` as the recording's blueprint, made active and default: the recording opens on
/// it, and the viewer adds no views of its own (automatic views and layout off).
pub fn send_layout(rec: &RecordingStream, layout: &Layout) -> Result<(), super::RecorderError> {
    let err = |e: &dyn std::fmt::Display| super::RecorderError::Stream(e.to_string());
    let (bp, storage) = RecordingStreamBuilder::new("voltwake")
        .recording_id("voltwake-blueprint")
        .blueprint()
        .memory()
        .map_err(|e| err(&e))?;
    // no wall clock in a recording, the blueprint's part included
    bp.set_log_time_enabled(false);
    bp.set_log_tick_enabled(false);
    bp.set_time_sequence("blueprint", 0);
    let root = Writer { bp: &bp, next: 0 }
        .node(layout, None)
        .map_err(|e| err(&e))?;
    // the root must be a container
    let root = if root.starts_with("container/") {
        root
    } else {
        let path = format!("container/{}", node_id(u32::MAX));
        bp.log(
            path.as_str(),
            &ContainerBlueprint::new(ContainerKind::Tabs)
                .with_contents([IncludedContent(root.as_str().into())]),
        )
        .map_err(|e| err(&e))?;
        path
    };
    let root_id = root.trim_start_matches("container/").to_owned();
    let root_uuid = Uuid {
        bytes: parse_uuid(&root_id).to_be_bytes(),
    };
    bp.log(
        "viewport",
        &ViewportBlueprint::new()
            .with_root_container(RootContainer(root_uuid))
            .with_auto_layout(AutoLayout(Bool(false)))
            .with_auto_views(AutoViews(Bool(false))),
    )
    .map_err(|e| err(&e))?;
    // the memory sink holds what was logged once the stream is flushed
    bp.flush_blocking().map_err(|e| err(&e))?;
    let msgs = storage.take();
    let Some(blueprint_id) = msgs.first().map(|m| m.store_id().clone()) else {
        return Ok(());
    };
    rec.send_blueprint(
        msgs,
        rerun::external::re_log_types::BlueprintActivationCommand {
            blueprint_id,
            make_active: true,
            make_default: true,
        },
    );
    Ok(())
}

/// The 128 bits of a UUID written by [`node_id`].
fn parse_uuid(text: &str) -> u128 {
    u128::from_str_radix(&text.replace('-', ""), 16).unwrap_or(0)
}
