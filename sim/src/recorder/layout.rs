//! What a vehicle wants a reviewer to see when its recording opens: a tree of views (a 3D
//! scene, plots, the events list) in rows, columns, grids and tabs, naming the entity paths each
//! view shows. Plain data, no viewer types: each vehicle class describes its own layout
//! ([`crate::runner::Simulation::layout`]) and the Rerun recorder turns it into a blueprint sent
//! inside the recording (`recorder::rerun_blueprint`, issue 13).

/// One node of a layout.
#[derive(Debug, Clone, PartialEq)]
pub enum Layout {
    /// A 3D view of everything under `origin` (the ENU scene: `world`).
    Scene3d { name: String, origin: String },
    /// A time-series plot of the listed series (entity paths), over the whole flight.
    Plot { name: String, series: Vec<String> },
    /// The text events (faults, mode and phase changes, limits) under `origin`.
    Events { name: String, origin: String },
    /// Side by side, with relative widths (empty: equal).
    Row {
        children: Vec<Layout>,
        shares: Vec<f32>,
    },
    /// One above the other, with relative heights (empty: equal).
    Column {
        children: Vec<Layout>,
        shares: Vec<f32>,
    },
    /// A grid of `columns` columns.
    Grid { children: Vec<Layout>, columns: u32 },
    /// Named tabs, the first one shown.
    Tabs { tabs: Vec<(String, Layout)> },
}

impl Layout {
    pub fn plot(name: &str, series: &[&str]) -> Self {
        Layout::Plot {
            name: name.to_owned(),
            series: series.iter().map(|s| (*s).to_owned()).collect(),
        }
    }
    pub fn scene(name: &str, origin: &str) -> Self {
        Layout::Scene3d {
            name: name.to_owned(),
            origin: origin.to_owned(),
        }
    }
    pub fn events(name: &str, origin: &str) -> Self {
        Layout::Events {
            name: name.to_owned(),
            origin: origin.to_owned(),
        }
    }
    pub fn grid(columns: u32, children: Vec<Layout>) -> Self {
        Layout::Grid { children, columns }
    }
    /// Named tabs; a tab holding a single view is wrapped in a column so the tab shows its own
    /// name, not the view's.
    pub fn tabs(tabs: Vec<(&str, Layout)>) -> Self {
        let wrap = |l: Layout| match l {
            v @ (Layout::Plot { .. } | Layout::Scene3d { .. } | Layout::Events { .. }) => {
                Layout::Column {
                    children: vec![v],
                    shares: Vec::new(),
                }
            }
            c => c,
        };
        Layout::Tabs {
            tabs: tabs
                .into_iter()
                .map(|(n, l)| (n.to_owned(), wrap(l)))
                .collect(),
        }
    }

    /// Every series path the plots of this layout name.
    pub fn plotted_series(&self) -> Vec<&str> {
        let mut out = Vec::new();
        self.walk(&mut |l| {
            if let Layout::Plot { series, .. } = l {
                out.extend(series.iter().map(String::as_str));
            }
        });
        out
    }

    /// Visit this node and every node below it.
    pub fn walk<'a>(&'a self, f: &mut dyn FnMut(&'a Layout)) {
        f(self);
        match self {
            Layout::Row { children, .. }
            | Layout::Column { children, .. }
            | Layout::Grid { children, .. } => children.iter().for_each(|c| c.walk(f)),
            Layout::Tabs { tabs } => tabs.iter().for_each(|(_, c)| c.walk(f)),
            _ => {}
        }
    }
}

/// The common frame of a flight recording: the 3D scene on the left, the tabs of plots on the
/// right above the events.
pub fn flight_layout(tabs: Vec<(&str, Layout)>) -> Layout {
    Layout::Row {
        children: vec![
            Layout::scene("Scene (ENU, m)", "world"),
            Layout::Column {
                children: vec![Layout::tabs(tabs), Layout::events("Events", "/")],
                shares: vec![3.0, 1.0],
            },
        ],
        shares: vec![2.0, 3.0],
    }
}
