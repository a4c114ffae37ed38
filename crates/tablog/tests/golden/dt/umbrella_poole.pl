% task: dt
% Poole's umbrella decision network: the forecast depends on the weather; for each forecast,
% decide whether to take the umbrella. Utilities of (umbrella, weather): 70, 20, 0, 100.
0.3::rain.
0.15::forecast(sunny); 0.25::forecast(cloudy); 0.6::forecast(rainy) :- rain.
0.7::forecast(sunny); 0.2::forecast(cloudy); 0.1::forecast(rainy) :- \+rain.

forecast_value(sunny).
forecast_value(cloudy).
forecast_value(rainy).
?::umbrella(F) :- forecast_value(F).

take :- forecast(F), umbrella(F).

outcome(take_rain) :- take, rain.
outcome(take_dry) :- take, \+rain.
outcome(leave_rain) :- \+take, rain.
outcome(leave_dry) :- \+take, \+rain.

utility(outcome(take_rain), 70).
utility(outcome(take_dry), 20).
utility(outcome(leave_rain), 0).
utility(outcome(leave_dry), 100).
