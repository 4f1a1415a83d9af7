"""Mission plans: the typed model, JSON and timepoint-listing readers and writers."""
