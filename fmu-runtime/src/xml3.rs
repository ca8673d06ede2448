//! The FMI 3.0 `modelDescription.xml` and `terminalsAndIcons.xml` emitters (in progress).
