//! A view of a run's record for the metrics: the time column and named
//! Real (`f64`) and Integer (`i32`) columns, all borrowed, all as long as
//! the time column. Whoever made the record (the native master's
//! row-major `Record`, the Python harness's structured array) lends its
//! columns; nothing here knows how the run was made.

/// Named columns of one record, borrowed (see the module documentation).
#[derive(Debug, Clone, Copy)]
pub struct Columns<'a> {
    time: &'a [f64],
    reals: &'a [(&'a str, &'a [f64])],
    ints: &'a [(&'a str, &'a [i32])],
}

impl<'a> Columns<'a> {
    /// The view over `time` and the named columns; refused when a column's
    /// length differs from the time column's or a name is given twice.
    pub fn new(
        time: &'a [f64],
        reals: &'a [(&'a str, &'a [f64])],
        ints: &'a [(&'a str, &'a [i32])],
    ) -> Result<Columns<'a>, String> {
        let n = time.len();
        let names = reals.iter().map(|(c, v)| (*c, v.len())).chain(ints.iter().map(|(c, v)| (*c, v.len())));
        let mut seen: Vec<&str> = Vec::new();
        for (name, len) in names {
            if name == "time" || seen.contains(&name) {
                return Err(format!("the record has the column {name} twice"));
            }
            if len != n {
                return Err(format!("the record's column {name} has {len} samples, its time column {n}"));
            }
            seen.push(name);
        }
        Ok(Columns { time, reals, ints })
    }

    /// The time column [s].
    pub fn time(&self) -> &'a [f64] {
        self.time
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The Real column `name`, if the record has it (`time` too).
    pub fn get_real(&self, name: &str) -> Option<&'a [f64]> {
        if name == "time" {
            return Some(self.time);
        }
        self.reals.iter().find(|(c, _)| *c == name).map(|(_, v)| *v)
    }

    /// The Integer column `name`, if the record has it.
    pub fn get_int(&self, name: &str) -> Option<&'a [i32]> {
        self.ints.iter().find(|(c, _)| *c == name).map(|(_, v)| *v)
    }

    /// The Real column `name`; an error naming it when the record has none.
    pub fn real(&self, name: &str) -> Result<&'a [f64], String> {
        self.get_real(name).ok_or_else(|| self.missing(name, "Real"))
    }

    /// The Integer column `name`; an error naming it when the record has none.
    pub fn int(&self, name: &str) -> Result<&'a [i32], String> {
        self.get_int(name).ok_or_else(|| self.missing(name, "Integer"))
    }

    fn missing(&self, name: &str, kind: &str) -> String {
        let other = if kind == "Real" { self.get_int(name).is_some() } else { self.get_real(name).is_some() };
        if other {
            format!("the record's column {name} is not a{} {kind} column", if kind == "Integer" { "n" } else { "" })
        } else {
            format!("the record has no column {name}")
        }
    }

    /// Refuse a time column that is empty, holds a NaN or does not
    /// increase strictly, naming the first offending sample.
    pub fn check_time(&self) -> Result<(), String> {
        let t = self.time;
        if t.is_empty() {
            return Err("the record has no sample".into());
        }
        if let Some(k) = t.iter().position(|x| !x.is_finite()) {
            return Err(format!("the record's time column is not finite at sample {k}: {}", t[k]));
        }
        if let Some(k) = t.windows(2).position(|w| w[1] <= w[0]) {
            return Err(format!(
                "the record's time column does not increase strictly: sample {} is {} s, sample {k} {} s",
                k + 1,
                t[k + 1],
                t[k]
            ));
        }
        Ok(())
    }

    /// Refuse a NaN in the Real column `name` (which must exist).
    pub fn check_no_nan(&self, name: &str) -> Result<&'a [f64], String> {
        let v = self.real(name)?;
        if let Some(k) = v.iter().position(|x| x.is_nan()) {
            return Err(format!("the record's column {name} is NaN at sample {k} (t = {} s)", self.time[k]));
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_by_name_and_refusals() {
        let t = [0.0, 0.01, 0.02];
        let v = [1.0, 2.0, 3.0];
        let m = [1, 2, 7];
        let reals = [("v_veh", &v[..])];
        let ints = [("mode", &m[..])];
        let c = Columns::new(&t, &reals, &ints).unwrap();
        assert_eq!(c.real("v_veh").unwrap(), v);
        assert_eq!(c.real("time").unwrap(), t);
        assert_eq!(c.int("mode").unwrap(), m);
        assert_eq!(c.real("w_eng").unwrap_err(), "the record has no column w_eng");
        assert_eq!(c.int("v_veh").unwrap_err(), "the record's column v_veh is not an Integer column");
        assert_eq!(c.real("mode").unwrap_err(), "the record's column mode is not a Real column");
        assert!(c.check_time().is_ok());

        let short = [1.0];
        let bad = [("v_veh", &short[..])];
        assert_eq!(
            Columns::new(&t, &bad, &[]).unwrap_err(),
            "the record's column v_veh has 1 samples, its time column 3"
        );
        let twice = [("v_veh", &v[..]), ("v_veh", &v[..])];
        assert!(Columns::new(&t, &twice, &[]).unwrap_err().contains("twice"));

        let back = [0.0, 0.02, 0.02];
        let e = Columns::new(&back, &[], &[]).unwrap().check_time().unwrap_err();
        assert!(e.contains("does not increase strictly: sample 2"), "{e}");
        let nan_t = [0.0, f64::NAN, 0.02];
        assert!(Columns::new(&nan_t, &[], &[]).unwrap().check_time().unwrap_err().contains("not finite at sample 1"));
        let nan_v = [1.0, f64::NAN, 3.0];
        let r = [("v_veh", &nan_v[..])];
        assert_eq!(
            Columns::new(&t, &r, &[]).unwrap().check_no_nan("v_veh").unwrap_err(),
            "the record's column v_veh is NaN at sample 1 (t = 0.01 s)"
        );
    }
}
